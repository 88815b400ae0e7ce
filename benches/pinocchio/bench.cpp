// Per-call time of Pinocchio's aba, rnea and crba on the UR5 and the Panda arm
// (fingers locked), beside kinodyn's generated C of the same trees
// (crates/kinodyn/benches/generated/*_dynamics.c), compiled in the same program
// with the same flags (-O3 -march=native).
//
// The models are Pinocchio's own, rebuilt joint by joint from dump_models.py's text
// (so that Pinocchio's algorithms are compiled here from its headers, not taken
// from the wheel's generic binaries). Before timing, the rebuilt model is checked
// against the values Python's Pinocchio wrote, and kinodyn's code against both.
//
//   bench MODEL_DIR            (reads MODEL_DIR/ur5.txt, MODEL_DIR/panda.txt)
//
// Each function runs over 256 random states in turn; a run is 400 000 calls; the
// figure is the median of 9 runs, in ns per call.

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
void ur5_aba(const double *q, const double *v, const double *tau, double *out);
void ur5_rnea(const double *q, const double *v, const double *a, double *out);
void ur5_crba(const double *q, double *out);
void panda_aba(const double *q, const double *v, const double *tau, double *out);
void panda_rnea(const double *q, const double *v, const double *a, double *out);
void panda_crba(const double *q, double *out);
}

using namespace pinocchio;
typedef void (*Forward)(const double *, const double *, const double *, double *);
typedef void (*Mass)(const double *, double *);

struct Reference {
  std::vector<Eigen::VectorXd> q, v, tau, a, aba, rnea;
  std::vector<Eigen::MatrixXd> crba;
};

static std::vector<double> read_numbers(std::istringstream &in, int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) in >> x[i];
  return x;
}

static Eigen::VectorXd vec(const std::vector<double> &x, int off, int n) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = x[off + i];
  return v;
}

static Model load(const std::string &path, Reference &ref) {
  Model model;
  std::ifstream file(path);
  if (!file) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    std::exit(2);
  }
  std::string line;
  std::vector<std::string> states;
  while (std::getline(file, line)) {
    std::istringstream in(line);
    std::string what;
    in >> what;
    if (what == "joint") {
      std::string kind;
      int parent;
      in >> kind >> parent;
      std::vector<double> x = read_numbers(in, 15);
      Eigen::Vector3d axis(x[0], x[1], x[2]);
      Eigen::Matrix3d r;
      r << x[3], x[4], x[5], x[6], x[7], x[8], x[9], x[10], x[11];
      SE3 placement(r, Eigen::Vector3d(x[12], x[13], x[14]));
      std::string name = "joint" + std::to_string(model.njoints);
      if (kind == "RX") model.addJoint(parent, JointModelRX(), placement, name);
      else if (kind == "RY") model.addJoint(parent, JointModelRY(), placement, name);
      else if (kind == "RZ") model.addJoint(parent, JointModelRZ(), placement, name);
      else if (kind == "PX") model.addJoint(parent, JointModelPX(), placement, name);
      else if (kind == "PY") model.addJoint(parent, JointModelPY(), placement, name);
      else if (kind == "PZ") model.addJoint(parent, JointModelPZ(), placement, name);
      else if (kind == "RevoluteUnaligned")
        model.addJoint(parent, JointModelRevoluteUnaligned(axis), placement, name);
      else if (kind == "PrismaticUnaligned")
        model.addJoint(parent, JointModelPrismaticUnaligned(axis), placement, name);
      else {
        std::fprintf(stderr, "%s: joint type %s not handled\n", path.c_str(), kind.c_str());
        std::exit(2);
      }
    } else if (what == "inertia") {
      int joint;
      in >> joint;
      std::vector<double> x = read_numbers(in, 10);
      Eigen::Matrix3d i;
      // xx xy yy xz yz zz
      i << x[4], x[5], x[7], x[5], x[6], x[8], x[7], x[8], x[9];
      model.appendBodyToJoint(joint, Inertia(x[0], Eigen::Vector3d(x[1], x[2], x[3]), i),
                              SE3::Identity());
    } else if (what == "state") {
      states.push_back(line);
    }
  }
  const int n = model.nv;
  for (const std::string &s : states) {
    std::istringstream in(s);
    std::string what;
    in >> what;
    std::vector<double> x = read_numbers(in, 6 * n + n * n);
    ref.q.push_back(vec(x, 0, n));
    ref.v.push_back(vec(x, n, n));
    ref.tau.push_back(vec(x, 2 * n, n));
    ref.a.push_back(vec(x, 3 * n, n));
    ref.aba.push_back(vec(x, 4 * n, n));
    ref.rnea.push_back(vec(x, 5 * n, n));
    Eigen::MatrixXd m(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) m(i, j) = x[6 * n + i * n + j];
    ref.crba.push_back(m);
  }
  return model;
}

static double rel(const Eigen::MatrixXd &a, const Eigen::MatrixXd &b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

// Median ns per call of `call(k)` over states k = 0, 1, ... (mod 256).
static double time_ns(const std::function<void(int)> &call) {
  const int calls = 400000, runs = 9;
  std::vector<double> t;
  for (int i = 0; i < 20000; ++i) call(i & 255);
  for (int r = 0; r < runs; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) call(i & 255);
    auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / calls);
  }
  std::sort(t.begin(), t.end());
  return t[runs / 2];
}

static volatile double sink;

static int run(const char *name, const std::string &dir, Forward k_aba, Forward k_rnea,
               Mass k_crba) {
  Reference ref;
  Model model = load(dir + "/" + name + ".txt", ref);
  Data data(model);
  const int n = model.nv;
  // Checks: the rebuilt model against Python's Pinocchio, kinodyn's code against it.
  double err_model = 0, err_kinodyn = 0;
  std::vector<double> out(n * n);
  for (size_t s = 0; s < ref.q.size(); ++s) {
    err_model = std::max(err_model, rel(aba(model, data, ref.q[s], ref.v[s], ref.tau[s]), ref.aba[s]));
    err_model = std::max(err_model, rel(rnea(model, data, ref.q[s], ref.v[s], ref.a[s]), ref.rnea[s]));
    Eigen::MatrixXd m = crba(model, data, ref.q[s]);
    m.triangularView<Eigen::StrictlyLower>() = m.transpose().triangularView<Eigen::StrictlyLower>();
    err_model = std::max(err_model, rel(m, ref.crba[s]));
    k_aba(ref.q[s].data(), ref.v[s].data(), ref.tau[s].data(), out.data());
    err_kinodyn = std::max(err_kinodyn, rel(Eigen::Map<Eigen::VectorXd>(out.data(), n), ref.aba[s]));
    k_rnea(ref.q[s].data(), ref.v[s].data(), ref.a[s].data(), out.data());
    err_kinodyn = std::max(err_kinodyn, rel(Eigen::Map<Eigen::VectorXd>(out.data(), n), ref.rnea[s]));
    k_crba(ref.q[s].data(), out.data());
    err_kinodyn = std::max(
        err_kinodyn,
        rel(Eigen::Map<Eigen::Matrix<double, -1, -1, Eigen::RowMajor>>(out.data(), n, n), ref.crba[s]));
  }
  std::printf("%s (n = %d): rebuilt model vs Python's Pinocchio %.1e, kinodyn's C vs Pinocchio %.1e (max relative)\n",
              name, n, err_model, err_kinodyn);
  if (err_model > 1e-10 || err_kinodyn > 1e-10) {
    std::printf("  MISMATCH: no timings\n");
    return 1;
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::VectorXd> q(256), v(256), tau(256), a(256);
  for (int k = 0; k < 256; ++k) {
    q[k] = randomConfiguration(model);
    v[k] = Eigen::VectorXd::NullaryExpr(n, [&]() { return u(rng); });
    tau[k] = Eigen::VectorXd::NullaryExpr(n, [&]() { return u(rng); });
    a[k] = Eigen::VectorXd::NullaryExpr(n, [&]() { return u(rng); });
  }
  double p_aba = time_ns([&](int k) { sink = aba(model, data, q[k], v[k], tau[k])[0]; });
  double p_aba_w = time_ns([&](int k) {
    sink = aba(model, data, q[k], v[k], tau[k], Convention::WORLD)[0];
  });
  double p_rnea = time_ns([&](int k) { sink = rnea(model, data, q[k], v[k], a[k])[0]; });
  double p_crba = time_ns([&](int k) { sink = crba(model, data, q[k])(0, 0); });
  double p_crba_w = time_ns([&](int k) { sink = crba(model, data, q[k], Convention::WORLD)(0, 0); });
  double k_a = time_ns([&](int k) {
    k_aba(q[k].data(), v[k].data(), tau[k].data(), out.data());
    sink = out[0];
  });
  double k_r = time_ns([&](int k) {
    k_rnea(q[k].data(), v[k].data(), a[k].data(), out.data());
    sink = out[0];
  });
  double k_c = time_ns([&](int k) {
    k_crba(q[k].data(), out.data());
    sink = out[0];
  });
  std::printf("  pinocchio aba   %7.1f ns   (Convention::WORLD %7.1f ns)\n", p_aba, p_aba_w);
  std::printf("  pinocchio rnea  %7.1f ns\n", p_rnea);
  std::printf("  pinocchio crba  %7.1f ns   (Convention::WORLD %7.1f ns; upper triangle only)\n", p_crba, p_crba_w);
  std::printf("  kinodyn C aba   %7.1f ns\n", k_a);
  std::printf("  kinodyn C rnea  %7.1f ns\n", k_r);
  std::printf("  kinodyn C crba  %7.1f ns   (both triangles)\n", k_c);
  return 0;
}

int main(int argc, char **argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bench MODEL_DIR\n");
    return 2;
  }
  std::printf("Pinocchio %d.%d.%d, Eigen %d.%d.%d\n", PINOCCHIO_MAJOR_VERSION, PINOCCHIO_MINOR_VERSION,
              PINOCCHIO_PATCH_VERSION, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  int bad = run("ur5", argv[1], ur5_aba, ur5_rnea, ur5_crba);
  bad |= run("panda", argv[1], panda_aba, panda_rnea, panda_crba);
  return bad;
}
