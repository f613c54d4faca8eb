ptv_add_test(test_core SOURCES test_tables.cpp test_config.cpp test_output_dir.cpp test_csv.cpp test_numbers.cpp test_hostile_input.cpp
             LIBS ptv::core LABELS unit)
