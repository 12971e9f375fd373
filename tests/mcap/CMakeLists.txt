# The MCAP module (format only); the CLI's export and the reference-reader check are in tests/app.
holoplan_add_test(test_mcap_format SOURCES test_mcap_format.cpp LIBS holoplan::mcap)
