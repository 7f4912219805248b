#pragma once
// The heap settings configureRuntime() and reserveHeap() share (heap_reserve.cpp).

namespace pcl_gaml::learn::detail {

/// glibc: tensors up to 32 MB from the heap, and up to 1 GB of freed heap kept mapped (its
/// defaults return large blocks to the kernel on free, and re-faulting those pages made the
/// backbone 5x slower on the VMs we measured). Elsewhere: nothing.
void keepFreedMemory();

}  // namespace pcl_gaml::learn::detail
