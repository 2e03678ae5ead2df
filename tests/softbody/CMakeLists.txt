soro_add_test(softbody_tests test_softbody.cpp)
