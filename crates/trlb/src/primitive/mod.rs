//! Primitive plans (paper §IV-A.1): orders of the dependency graph with external buffers.
