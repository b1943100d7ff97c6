#include "common/random.h"
#include <pcl/symmatch/geometry/laplace_beltrami.h>

#include "support/temporary_directory.h"
#include "support/test_datasets.h"
#include "support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <utility>

using namespace pcl::symmatch;
using namespace pcl::symmatch::test;

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

/** \brief n points spread evenly over the unit sphere (the Fibonacci spiral). */
Cloud
fibonacciSphere (int n)
{
  Cloud cloud;
  const double golden = M_PI * (3.0 - std::sqrt (5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt (1.0 - z * z);
    cloud.push_back (pcl::PointXYZ (static_cast<float> (r * std::cos (golden * i)),
                                    static_cast<float> (r * std::sin (golden * i)), static_cast<float> (z)));
  }
  return cloud;
}

/** \brief n points drawn uniformly on the unit sphere. */
Cloud
randomSphere (int n, std::uint64_t seed)
{
  Random random (seed);
  Cloud cloud;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = Eigen::Vector3d (random.normal (), random.normal (), random.normal ()).normalized ();
    cloud.push_back (
        pcl::PointXYZ (static_cast<float> (p.x ()), static_cast<float> (p.y ()), static_cast<float> (p.z ())));
  }
  return cloud;
}

/** \brief The largest relative error of eigenvalues 1 to 24 against the unit sphere's
 * l (l + 1), each with multiplicity 2 l + 1.
 */
double
sphereEigenvalueError (const Eigen::VectorXd& eigenvalues)
{
  double worst = 0.0;
  int index = 1;
  for (int l = 1; l <= 4; ++l)
    for (int m = 0; m < 2 * l + 1; ++m, ++index) {
      const double exact = l * (l + 1.0);
      worst = std::max (worst, std::abs (eigenvalues[index] - exact) / exact);
    }
  return worst;
}

/** \brief Symmetric, rows summing to 0, positive mass, and M-orthonormal eigenvectors. */
void
expectValidOperator (const SparseMatrix& stiffness, const Eigen::VectorXd& mass)
{
  const SparseMatrix transpose = stiffness.transpose ();
  EXPECT_LT ((stiffness - transpose).norm (), 1e-12 * stiffness.norm ());
  const Eigen::VectorXd row_sums = stiffness * Eigen::VectorXd::Ones (stiffness.cols ());
  EXPECT_LT (row_sums.cwiseAbs ().maxCoeff (), 1e-10 * stiffness.diagonal ().maxCoeff ());
  EXPECT_GT (mass.minCoeff (), 0.0);
  // Positive semi-definite: no direction of negative energy among random ones.
  Random random (3);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd x (stiffness.cols ());
    for (Eigen::Index i = 0; i < x.size (); ++i)
      x[i] = random.normal ();
    EXPECT_GE (x.dot (stiffness * x), 0.0);
  }
}

void
expectOrthonormal (const LaplacianBasis& basis)
{
  const Eigen::MatrixXd gram = basis.eigenvectors.transpose () * basis.mass.asDiagonal () * basis.eigenvectors;
  EXPECT_LT ((gram - Eigen::MatrixXd::Identity (gram.rows (), gram.cols ())).cwiseAbs ().maxCoeff (), 1e-8);
  for (Eigen::Index i = 1; i < basis.eigenvalues.size (); ++i)
    EXPECT_LE (basis.eigenvalues[i - 1], basis.eigenvalues[i]);
}

}  // namespace

TEST (LaplaceBeltrami, MeshSphereSpectrumIsLTimesLPlusOne)
{
  Cloud cloud;
  Triangles triangles;
  icosphere (5, cloud, triangles);
  SparseMatrix stiffness;
  Eigen::VectorXd mass;
  std::string error;
  ASSERT_TRUE (meshLaplacian (cloud, triangles, stiffness, mass, error)) << error;
  expectValidOperator (stiffness, mass);
  EXPECT_NEAR (4.0 * M_PI, mass.sum (), 0.01);
  LaplacianBasis basis;
  ASSERT_TRUE (computeBasis (stiffness, mass, 25, basis, error)) << error;
  expectOrthonormal (basis);
  EXPECT_NEAR (0.0, basis.eigenvalues[0], 1e-8);
  const double worst = sphereEigenvalueError (basis.eigenvalues);
  std::cout << "icosphere mesh 10242: largest relative error of eigenvalues 1-24 " << 100.0 * worst << " %\n";
  // Measured: 0.17 %.
  EXPECT_LT (worst, 0.005);
}

TEST (LaplaceBeltrami, CloudSphereSpectrumIsLTimesLPlusOne)
{
  Cloud icosphere_vertices;
  Triangles unused;
  icosphere (5, icosphere_vertices, unused);
  const std::pair<const char*, Cloud> clouds[] = {{"Fibonacci cloud 5000", fibonacciSphere (5000)},
                                                  {"random cloud 5000", randomSphere (5000, 1)},
                                                  {"icosphere vertices as a cloud 10242", icosphere_vertices}};
  for (const auto& [name, cloud] : clouds) {
    SparseMatrix stiffness;
    Eigen::VectorXd mass;
    std::string error;
    ASSERT_TRUE (cloudLaplacian (cloud, 30, stiffness, mass, error)) << error;
    expectValidOperator (stiffness, mass);
    EXPECT_NEAR (4.0 * M_PI, mass.sum (), 0.05 * 4.0 * M_PI);
    LaplacianBasis basis;
    ASSERT_TRUE (computeBasis (stiffness, mass, 25, basis, error)) << error;
    expectOrthonormal (basis);
    EXPECT_NEAR (0.0, basis.eigenvalues[0], 1e-8);
    const double worst = sphereEigenvalueError (basis.eigenvalues);
    std::cout << name << ": largest relative error of eigenvalues 1-24 " << 100.0 * worst << " %, mass sum / 4 pi "
              << mass.sum () / (4.0 * M_PI) << "\n";
    // Measured: 0.46 % (Fibonacci), 1.14 % (random), 0.17 % (icosphere: its own mesh again).
    EXPECT_LT (worst, 0.03);
  }
}

TEST (LaplaceBeltrami, HundredEigenpairsAreDeterministic)
{
  Cloud grid;
  Triangles triangles;
  flatGrid (70, grid, triangles);
  const Cloud cloud = fibonacciSphere (5000);
  for (const bool mesh : {true, false}) {
    LaplacianBasis basis, again;
    std::string error;
    ASSERT_TRUE (computeShapeBasis (mesh ? grid : cloud, mesh ? triangles : Triangles (), 100, basis, error)) << error;
    EXPECT_EQ (100, basis.eigenvectors.cols ());
    expectOrthonormal (basis);
    ASSERT_TRUE (computeShapeBasis (mesh ? grid : cloud, mesh ? triangles : Triangles (), 100, again, error));
    EXPECT_EQ (basis.eigenvalues, again.eigenvalues);
    EXPECT_EQ (basis.eigenvectors, again.eigenvectors);
  }
  // The unit square's Neumann spectrum: pi^2 (a^2 + b^2), so 0, pi^2, pi^2, 2 pi^2, 4 pi^2.
  LaplacianBasis basis;
  std::string error;
  ASSERT_TRUE (computeShapeBasis (grid, triangles, 6, basis, error)) << error;
  const double exact[] = {0.0, 1.0, 1.0, 2.0, 4.0, 4.0};
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR (exact[i] * M_PI * M_PI, basis.eigenvalues[i], 0.01 * M_PI * M_PI) << i;
}

TEST (LaplaceBeltrami, BadCloudsAreRefused)
{
  const Cloud good = fibonacciSphere (200);
  auto refusal = [] (const Cloud& cloud, int neighbours = 30) {
    SparseMatrix stiffness (1, 1);
    Eigen::VectorXd mass (1);
    std::string error;
    EXPECT_FALSE (cloudLaplacian (cloud, neighbours, stiffness, mass, error));
    EXPECT_EQ (1, stiffness.rows ());
    EXPECT_EQ (1, mass.size ());
    return error;
  };
  EXPECT_EQ ("no points", refusal (Cloud ()));
  Cloud two;
  two.push_back (pcl::PointXYZ (0, 0, 0));
  two.push_back (pcl::PointXYZ (1, 0, 0));
  EXPECT_EQ ("fewer than 3 points", refusal (two));
  EXPECT_NE (std::string::npos, refusal (good, 1).find ("at least 2 neighbours"));
  Cloud nan = good;
  nan[7].z = std::numeric_limits<float>::quiet_NaN ();
  EXPECT_EQ ("point 7 has a non-finite coordinate", refusal (nan));
  Cloud duplicated = good;
  duplicated[150] = duplicated[20];
  EXPECT_EQ ("points 20 and 150 coincide", refusal (duplicated));
  Cloud line;
  for (int i = 0; i < 10; ++i)
    line.push_back (pcl::PointXYZ (static_cast<float> (i), 0, 0));
  EXPECT_NE (std::string::npos, refusal (line).find ("forms no triangle"));

  // The smallest clouds work: three points are one triangle, found from each corner.
  Cloud triangle = two;
  triangle.push_back (pcl::PointXYZ (0, 1, 0));
  SparseMatrix stiffness;
  Eigen::VectorXd mass;
  std::string error;
  ASSERT_TRUE (cloudLaplacian (triangle, 30, stiffness, mass, error)) << error;
  SparseMatrix mesh_stiffness;
  Eigen::VectorXd mesh_mass;
  ASSERT_TRUE (meshLaplacian (triangle, {{0, 1, 2}}, mesh_stiffness, mesh_mass, error)) << error;
  EXPECT_LT ((stiffness - mesh_stiffness).norm (), 1e-12);
  EXPECT_LT ((mass - mesh_mass).norm (), 1e-12);
}

TEST (LaplaceBeltrami, BadOperatorsAndCountsAreRefused)
{
  Cloud cloud;
  Triangles triangles;
  flatGrid (4, cloud, triangles);
  SparseMatrix stiffness;
  Eigen::VectorXd mass;
  std::string error;
  ASSERT_TRUE (meshLaplacian (cloud, triangles, stiffness, mass, error)) << error;
  auto refusal = [] (const SparseMatrix& k, const Eigen::VectorXd& m, int count) {
    LaplacianBasis basis;
    basis.eigenvalues = Eigen::VectorXd::Ones (1);
    std::string error;
    EXPECT_FALSE (computeBasis (k, m, count, basis, error));
    EXPECT_EQ (1, basis.eigenvalues.size ());
    return error;
  };
  EXPECT_NE (std::string::npos, refusal (stiffness, mass, 25).find ("fewer than the points"));
  EXPECT_NE (std::string::npos, refusal (stiffness, mass, 0).find ("at least 1"));
  EXPECT_NE (std::string::npos, refusal (stiffness, mass.head (3), 2).find ("of one size"));
  EXPECT_NE (std::string::npos, refusal (SparseMatrix (), Eigen::VectorXd (), 1).find ("not empty"));
  Eigen::VectorXd bad_mass = mass;
  bad_mass[3] = 0.0;
  EXPECT_NE (std::string::npos, refusal (stiffness, bad_mass, 2).find ("positive"));
  SparseMatrix asymmetric = stiffness;
  asymmetric.coeffRef (0, 1) += 1.0;
  EXPECT_NE (std::string::npos, refusal (asymmetric, mass, 2).find ("not symmetric"));
  SparseMatrix not_finite = stiffness;
  not_finite.coeffRef (0, 0) = std::numeric_limits<double>::infinity ();
  EXPECT_NE (std::string::npos, refusal (not_finite, mass, 2).find ("non-finite"));

  // The largest count works: all but one eigenpair of a 25-vertex grid.
  LaplacianBasis basis;
  ASSERT_TRUE (computeBasis (stiffness, mass, 24, basis, error)) << error;
  expectOrthonormal (basis);
  LaplacianBasis unchanged;
  EXPECT_FALSE (computeShapeBasis (Cloud (), {}, 10, unchanged, error));
  EXPECT_EQ ("no points", error);
  EXPECT_FALSE (computeShapeBasis (cloud, {{0, 1, 99}}, 10, unchanged, error));
  EXPECT_NE (std::string::npos, error.find ("out of range"));
  EXPECT_EQ (0, unchanged.eigenvectors.size ());
}

TEST (LaplaceBeltrami, FileBasisIsTheMeshsForAnOffWithFacesElseTheClouds)
{
  Cloud sphere;
  Triangles triangles;
  icosphere (2, sphere, triangles);
  TemporaryDirectory directory ("laplace_beltrami");
  ASSERT_FALSE (directory.path ().empty ());
  const std::string mesh_path = directory.path () + "/mesh.OFF", faceless_path = directory.path () + "/faceless.off",
                    ply_path = directory.path () + "/cloud.ply";
  writeEllipsoid (mesh_path, sphere, triangles, 1.0f, 1.0f, 1.0f, 0.0f);
  std::ofstream faceless (faceless_path), ply (ply_path);
  faceless << "OFF\n" << sphere.size () << " 0 0\n";
  ply << "ply\nformat ascii 1.0\nelement vertex " << sphere.size ()
      << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const pcl::PointXYZ& p : sphere) {
    faceless << p.x << " " << p.y << " " << p.z << "\n";
    ply << p.x << " " << p.y << " " << p.z << "\n";
  }
  faceless.close ();
  ply.close ();

  LaplacianBasis mesh_basis, cloud_basis;
  std::string error;
  ASSERT_TRUE (computeShapeBasis (sphere, triangles, 10, mesh_basis, error)) << error;
  ASSERT_TRUE (computeShapeBasis (sphere, {}, 10, cloud_basis, error)) << error;
  const std::pair<std::string, bool> files[] = {{mesh_path, true}, {faceless_path, false}, {ply_path, false}};
  for (const auto& [path, mesh] : files) {
    LaplacianBasis basis;
    bool used_mesh = !mesh;
    ASSERT_TRUE (computeFileBasis (path, sphere, 10, basis, used_mesh, error)) << path << ": " << error;
    EXPECT_EQ (mesh, used_mesh) << path;
    EXPECT_EQ ((mesh ? mesh_basis : cloud_basis).eigenvectors, basis.eigenvectors) << path;
  }

  // A refusal names the file and leaves the outputs as they were.
  LaplacianBasis unchanged;
  bool used_mesh = true;
  EXPECT_FALSE (computeFileBasis (ply_path, sphere, int (sphere.size ()), unchanged, used_mesh, error));
  EXPECT_EQ (0u, error.rfind (ply_path + ": ", 0)) << error;
  EXPECT_NE (std::string::npos, error.find ("fewer than the points")) << error;
  EXPECT_TRUE (used_mesh);
  EXPECT_EQ (0, unchanged.eigenvectors.size ());
}
