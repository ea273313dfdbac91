#pragma once
// ROS 1's generated message headers (and ros/serialization.h) name
// `ContainerAllocator::template rebind<T>::other`, which C++20 removed from
// std::allocator. The build copies those headers with that phrase replaced
// by ::coexplore_rebind<ContainerAllocator>::template rebind<T>::other
// (cxx20_headers.cmake), which is the same type through allocator_traits.
#include <memory>

template <class Allocator>
struct coexplore_rebind {
  template <class T>
  struct rebind {
    using other = typename std::allocator_traits<Allocator>::template rebind_alloc<T>;
  };
};
