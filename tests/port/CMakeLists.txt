# A second host of the many-light module (toy_host.h, one file, no host/ code): it links the module alone.
lc_add_test(test_port lc_integrator test_port.cpp)
