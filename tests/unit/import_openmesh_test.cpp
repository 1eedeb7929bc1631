// placeholder while the test is written
#include <gtest/gtest.h>
