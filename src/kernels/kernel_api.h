#pragma once

// The kernels library hides everything but the entry points so marked (its Eigen included).
#define PCL_SYMMATCH_KERNEL_API __attribute__ ((visibility ("default")))
