# Formatter tests (mirror format/): layout rules, the diff, and every model and database of the
# repository formatted idempotently without changing the normalized model.
ksmc_add_test(format_test SOURCES format_test.cpp diff_test.cpp LIBS ksmc::format)
ksmc_add_test(format_corpus_test SOURCES corpus_test.cpp LIBS ksmc::format ksmc_model)
