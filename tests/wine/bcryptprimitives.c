/* Test-only stand-in for Windows' bcryptprimitives.dll, which Wine 8 lacks: Rust's std (since
 * 1.78) imports ProcessPrng from it for its random hash seeds. Built with mingw-w64 by
 * tests/python/test_platforms.py and placed beside aerostat.exe in a scratch folder; never
 * packaged. The bytes come from RtlGenRandom (advapi32's SystemFunction036), which Wine has. */
#include <windows.h>

BOOLEAN NTAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG n = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, n)) {
            return FALSE;
        }
        data += n;
        length -= n;
    }
    return TRUE;
}
