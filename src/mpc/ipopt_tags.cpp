#include "mpc/ipopt_tags.hpp"

#include <coin/IpTaggedObject.hpp>

#include <type_traits>

// Ipopt::TaggedObject::unique_tag_ is private (ObjectChanged(), inline in Ipopt's
// header, reads and increments it); libipopt exports it as a thread-local symbol, named
// here by its mangled name. Without it (another Ipopt than 3.11/3.12) the link fails
// rather than the tags silently staying per thread.
extern __thread Ipopt::TaggedObject::Tag ipopt_unique_tag __asm__("_ZN5Ipopt12TaggedObject11unique_tag_E");

namespace advroad::mpc {

static_assert(std::is_same_v<Ipopt::TaggedObject::Tag, unsigned>, "Ipopt's tags are unsigned int in 3.11");

IpoptTagScope::IpoptTagScope(IpoptTagCounter& counter) : counter_(counter), thread_next_(ipopt_unique_tag) {
  ipopt_unique_tag = counter_.next;
}

IpoptTagScope::~IpoptTagScope() {
  counter_.next = ipopt_unique_tag;
  ipopt_unique_tag = thread_next_;
}

}  // namespace advroad::mpc
