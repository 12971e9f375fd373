# Tests for app are added here.
