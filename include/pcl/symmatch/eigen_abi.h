#pragma once

/** \file
 * \brief Eigen's memory layout, which must be the same in the library, in Debian's PCL and
 * in every program that includes these headers.
 *
 * Eigen matrices and PCL clouds are allocated on one side of the library boundary and freed
 * on the other, and structs holding fixed-size Eigen members are laid out by both. Built for
 * baseline x86-64, as the library and Debian's PCL are, Eigen aligns to 16 bytes and takes its
 * heap memory from malloc. Built with AVX or AVX-512 (-march=native), it aligns to 32 or 64
 * bytes and allocates with an offset of its own, which the other side's free cannot undo: the
 * program crashes in the first call that frees a matrix the other side allocated. Defining
 * EIGEN_MAX_ALIGN_BYTES=16 and EIGEN_MALLOC_ALREADY_ALIGNED=1 keeps such a program's own code
 * vectorised and its layout the library's; the CMake target pcl_symmatch::pcl_symmatch defines
 * both. Every public header that exposes Eigen or PCL types includes this one, directly or
 * through another of ours, so that a mismatch is a compile error rather than that crash.
 *
 * Under AddressSanitizer Eigen allocates with its own offset whatever the alignment (it does
 * not trust the sanitizer's malloc), as the sanitized library does; there only the layout is
 * checked.
 */

#include <Eigen/Core>

#if EIGEN_MAX_STATIC_ALIGN_BYTES != 16 || (!EIGEN_MALLOC_ALREADY_ALIGNED && !defined(__SANITIZE_ADDRESS__))
#error "pcl_symmatch: Eigen's alignment differs from the library's and PCL's (a -march or -mavx flag?): define EIGEN_MAX_ALIGN_BYTES=16 and EIGEN_MALLOC_ALREADY_ALIGNED=1, as the CMake target pcl_symmatch::pcl_symmatch does"
#endif
