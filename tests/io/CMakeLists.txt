# io tests
cubefsi_add_test(test_case_config SOURCES test_case_config.cpp LIBS cubefsi_io LABELS io)
