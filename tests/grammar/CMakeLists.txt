# Grammar tests (mirror grammar/): constructs, precedence, errors, printing, corpus.
ksmc_add_test(grammar_scan_test SOURCES scan_test.cpp LIBS ksmc::grammar)
ksmc_add_test(grammar_mln_parser_test SOURCES mln_parser_test.cpp LIBS ksmc::grammar)
ksmc_add_test(grammar_mln_errors_test SOURCES mln_errors_test.cpp LIBS ksmc::grammar)
ksmc_add_test(grammar_db_parser_test SOURCES db_parser_test.cpp LIBS ksmc::grammar)
ksmc_add_test(grammar_print_test SOURCES print_test.cpp LIBS ksmc::grammar)
ksmc_add_test(grammar_corpus_test SOURCES corpus_test.cpp LIBS ksmc::grammar)
ksmc_add_test(grammar_dialect_test SOURCES dialect_test.cpp LIBS ksmc::grammar)
ksmc_add_test(grammar_db_simple_line_test SOURCES db_simple_line_test.cpp LIBS ksmc::grammar)
