/* bcryptprimitives.dll for wine 8 in the tests only, never shipped.
 *
 * Rust's standard library on Windows imports ProcessPrng from bcryptprimitives.dll (Windows 10 and
 * later have it); wine 8.0 has no such export, so a Rust program or DLL does not load there. This
 * stub, put beside the test master's .exe, exports ProcessPrng and fills the buffer from
 * RtlGenRandom (advapi32's SystemFunction036, which wine implements). Built by tests/test_platforms.py
 * with the zig of the pinned ziglang wheel:
 *   python -m ziglang cc -target x86_64-windows-gnu -shared -o bcryptprimitives.dll bcryptprimitives.c -ladvapi32
 */
#include <stddef.h>

typedef unsigned char BOOLEAN;
typedef int BOOL;

__declspec(dllimport) BOOLEAN __stdcall SystemFunction036(void *buffer, unsigned long length);

__declspec(dllexport) BOOL __stdcall ProcessPrng(unsigned char *data, size_t length) {
    while (length > 0) {
        unsigned long chunk = length > 0x40000000u ? 0x40000000u : (unsigned long)length;
        if (!SystemFunction036(data, chunk)) {
            return 0;
        }
        data += chunk;
        length -= chunk;
    }
    return 1;
}
