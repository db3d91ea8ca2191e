dingdent_test(NAME common SOURCES test_printable.cpp LIBS dingdent::common)
