#pragma once
// Ipopt's tags, kept per application so that an application may be solved on any
// thread.
//
// Ipopt 3.11 caches what it computes from its vectors and matrices (norms, the NLP's
// function values, whole intermediate results) under the tags the operands had, and
// takes an unchanged tag for an unchanged value. A tag is drawn from a counter when an
// object changes; as Debian builds Ipopt 3.11.9 that counter is thread-local
// (TaggedObject::unique_tag_, __thread). Tags are therefore unique only among the
// objects one thread changed. An application that moves between threads, as a fleet's
// vehicles do in the solve pool, can give an object a tag another thread already gave
// it, or another of the application's objects: a cached result of an older value is
// taken for the new one (e.g. the NLP not evaluated at a new point) and the solve's
// numbers depend on which threads solved which vehicle before.
//
// An IpoptTagScope makes the calling thread draw its tags from the application's own
// counter while the scope lives: every application gets unique tags from one
// sequence, the same whichever threads run it. Tags of different applications may
// coincide; Ipopt never compares them (no object is shared between applications).
namespace advroad::mpc {

// The next tag an application's objects get (Ipopt's counter starts at 1).
struct IpoptTagCounter {
  unsigned next = 1;
};

// Swaps `counter` in as the calling thread's Ipopt tag counter; the destructor keeps
// where it got to and puts the thread's own counter back. Not to be nested for one
// counter, nor moved across threads.
class IpoptTagScope {
 public:
  explicit IpoptTagScope(IpoptTagCounter& counter);
  ~IpoptTagScope();
  IpoptTagScope(const IpoptTagScope&) = delete;
  IpoptTagScope& operator=(const IpoptTagScope&) = delete;

 private:
  IpoptTagCounter& counter_;
  unsigned thread_next_;
};

}  // namespace advroad::mpc
