// Process-wide allocator policy for the large, short-lived buffers of simulation and inference.
#pragma once

namespace sb {

// Keeps freed large buffers in the heap for reuse. glibc maps every allocation above its mmap
// threshold afresh and the kernel zero-fills its pages on first touch, so buffers of a few MB made
// once per sweep or per forward pass cost page faults every time (measured: the light DAE's
// 600 x 600 pass 70 ms instead of 14 ms; an HDL-64E sweep about 13 % slower). Raises the mmap
// threshold to 64 MiB and the trim threshold to 256 MiB; idempotent, thread-safe.
void keep_large_allocations();

}  // namespace sb
