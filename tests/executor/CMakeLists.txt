# Tests for executor are added here.
