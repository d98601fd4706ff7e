#pragma once
// A thread's own scratch object without C++'s thread_local. glibc registers a thread_local's
// destructor (__cxa_thread_atexit_impl) under the dynamic loader's lock, and the video module's
// dlopen holds that lock while it loads libav's 130-odd libraries (55-90 ms at a render's
// start): a thread's first use of each such thread_local waited for it, the main thread's while
// reading a scene with formula warps, the workers' at their first frame. A key of POSIX
// thread-specific data takes no lock of the loader's. Header-only, shared by render and encode.
#include <pthread.h>

#include <cstdlib>

namespace warpreel {

/// The calling thread's own T for call site Tag (any type unique to it), made by T() on the
/// thread's first call and destroyed when the thread ends: a function-local thread_local that
/// does not wait for a dlopen in progress.
template <class T, class Tag>
T& PerThread() {
  static const pthread_key_t key = [] {
    pthread_key_t k;
    if (pthread_key_create(&k, [](void* p) { delete static_cast<T*>(p); }) != 0) std::abort();
    return k;
  }();
  void* p = pthread_getspecific(key);
  if (!p) {
    p = new T();
    if (pthread_setspecific(key, p) != 0) std::abort();
  }
  return *static_cast<T*>(p);
}

}  // namespace warpreel
