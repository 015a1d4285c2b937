#pragma once
// Binds advroad's sparse LDL^T (mpc/sparse_ldlt.hpp) into Ipopt 3.11 as its linear
// solver, through Ipopt's Pardiso interface.
//
// Ipopt 3.11 as Debian builds it can factorise its KKT systems with MUMPS, or with
// Pardiso or HSL loaded from a shared library at run time; no custom solver can be
// plugged in through its public headers. Its Pardiso interface calls the C entry
// points pardisoinit_ and pardiso_ (and LSL_loadPardisoLib, to load them) through
// libipopt's PLT, so the dynamic linker binds those calls to the executable's own
// definitions first, the same mechanism as the Ipopt clock in controller.cpp. This
// file's translation unit defines the three: with the Ipopt option
// `linear_solver pardiso`, Ipopt factorises with SparseLdlt; no Pardiso library is
// ever loaded. Each solver instance lives in the handle array Ipopt hands in (PT[0]),
// so there is no global state.
//
// Supported: matrix type -2 (real symmetric indefinite), phases 11, 12, 13, 22, 23,
// 33 and -1; the solution overwrites the right-hand side (IPARM(6) = 1, as Ipopt
// asks); IPARM(14) reports perturbed pivots, IPARM(22)/(23) the inertia.

namespace advroad::mpc {

// True when Ipopt's calls to pardiso_ reach advroad's definition (checked with dlsym).
// Anything else means Ipopt would try to load a real Pardiso library.
bool ldlt_bound_into_ipopt();

}  // namespace advroad::mpc
