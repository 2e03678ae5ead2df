# The SoftRobots tutorial cable robots of scenes/softrobots/ against SOFA's reference and against
# their own dynamic runs (reference data outside the repository: skipped when absent).
soro_add_test(softrobots_tests test_softrobots.cpp)
