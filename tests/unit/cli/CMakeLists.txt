# common/cli: the CLI11 front every binary parses its command line with.
agdds_unit_test(NAME test_cli SOURCES test_cli.cpp LIBS agdds_cli)
