#pragma once
// A polymorphic plug-in held by value: copying the holder deep-copies the object through its
// clone(), so a filter that holds plug-ins can use the compiler's copy (an outage study branches
// the whole filter, plug-in state included).
#include <memory>
#include <utility>

namespace dkf::filter {

/// T must offer `std::unique_ptr<T> clone() const`.
template <class T>
class Cloned {
 public:
  Cloned() = default;
  Cloned(std::unique_ptr<T> p) : p_(std::move(p)) {}  // NOLINT: implicit, like unique_ptr
  Cloned(const Cloned& o) : p_(o.p_ ? o.p_->clone() : nullptr) {}
  Cloned(Cloned&&) noexcept = default;
  Cloned& operator=(const Cloned& o) {
    if (this != &o) p_ = o.p_ ? o.p_->clone() : nullptr;
    return *this;
  }
  Cloned& operator=(Cloned&&) noexcept = default;

  explicit operator bool() const { return static_cast<bool>(p_); }
  T* get() const { return p_.get(); }
  T* operator->() const { return p_.get(); }
  T& operator*() const { return *p_; }

 private:
  std::unique_ptr<T> p_;
};

}  // namespace dkf::filter
