#include "mpc/ipopt_ldlt_binding.hpp"

#include <dlfcn.h>

#include <cstdio>
#include <exception>
#include <new>
#include <stdexcept>

#include "mpc/sparse_ldlt.hpp"

namespace {

using advroad::mpc::LdltInertia;
using advroad::mpc::SparseLdlt;

// Pardiso's error codes, as Ipopt's Pardiso interface reads them.
constexpr int kNoError = 0;
constexpr int kInputInconsistent = -1;
constexpr int kNotEnoughMemory = -2;
constexpr int kReorderingProblem = -3;
constexpr int kInternalError = -11;

// Pardiso's IPARM, 0-based as Ipopt indexes it.
constexpr int kIparmRefinementSteps = 6;
constexpr int kIparmPerturbedPivots = 13;
constexpr int kIparmPositive = 21;
constexpr int kIparmNegative = 22;

constexpr int kSymmetricIndefinite = -2;

struct Handle {
  SparseLdlt ldlt;
  bool analysed = false;
  bool factorised = false;
};

// The solver lives in the first slot of Pardiso's handle array.
int run_phase(void** pt, int phase, int n, const double* a, const int* ia, const int* ja, int nrhs, int* iparm,
              double* b) {
  auto* handle = static_cast<Handle*>(pt[0]);
  if (phase == -1 || phase == 0) {
    delete handle;
    pt[0] = nullptr;
    return kNoError;
  }
  const int first = phase / 10, last = phase % 10;
  if (first < 1 || first > 3 || last < first || last > 3) return kInputInconsistent;
  if (!handle) {
    handle = new Handle;
    pt[0] = handle;
  }
  if (first == 1) {
    handle->analysed = handle->factorised = false;  // stays so if the analysis throws
    handle->ldlt.analyze(n, ia, ja, 1, a);
    handle->analysed = true;
  }
  if (!handle->analysed || handle->ldlt.size() != n) return kInputInconsistent;
  if (first <= 2 && last >= 2) {
    const LdltInertia inertia = handle->ldlt.factorize(a);
    iparm[kIparmPerturbedPivots] = inertia.perturbed;
    iparm[kIparmPositive] = inertia.positive;
    iparm[kIparmNegative] = inertia.negative;
    handle->factorised = true;
  }
  if (last == 3) {
    if (!handle->factorised) return kInputInconsistent;
    for (int r = 0; r < nrhs; ++r) handle->ldlt.solve(b + static_cast<long>(r) * n);
    iparm[kIparmRefinementSteps] = 0;
  }
  return kNoError;
}

}  // namespace

extern "C" {

// Pardiso 4's initialisation: an empty handle and default parameters.
void pardisoinit_(void* pt, const int* mtype, const int* /*solver*/, int* iparm, double* dparm, int* error) {
  void** handle = static_cast<void**>(pt);
  for (int i = 0; i < 64; ++i) {
    handle[i] = nullptr;
    iparm[i] = 0;
    dparm[i] = 0.0;
  }
  *error = *mtype == kSymmetricIndefinite ? kNoError : kInputInconsistent;
}

void pardiso_(void** pt, const int* /*maxfct*/, const int* /*mnum*/, const int* mtype, const int* phase,
              const int* n, const double* a, const int* ia, const int* ja, const int* /*perm*/, const int* nrhs,
              int* iparm, const int* /*msglvl*/, double* b, double* /*x*/, int* error, double* /*dparm*/) {
  if (*mtype != kSymmetricIndefinite && *phase > 0) {
    *error = kInputInconsistent;
    return;
  }
  // No exception may cross into Ipopt's C calling code.
  try {
    *error = run_phase(pt, *phase, *n, a, ia, ja, *nrhs, iparm, b);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "advroad: %s\n", e.what());
    *error = kReorderingProblem;
  } catch (const std::bad_alloc&) {
    *error = kNotEnoughMemory;
  } catch (...) {
    *error = kInternalError;
  }
}

// Ipopt asks its loader for a Pardiso library before it uses the interface; the entry
// points above are that library.
int LSL_loadPardisoLib(const char* /*libname*/, char* /*msgbuf*/, int /*msglen*/) { return 0; }

}  // extern "C"

namespace advroad::mpc {

bool ldlt_bound_into_ipopt() {
  return dlsym(RTLD_DEFAULT, "pardiso_") == reinterpret_cast<void*>(&pardiso_) &&
         dlsym(RTLD_DEFAULT, "LSL_loadPardisoLib") == reinterpret_cast<void*>(&LSL_loadPardisoLib);
}

}  // namespace advroad::mpc
