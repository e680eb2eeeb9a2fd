/* Test scaffolding only, never packed into an FMU: Wine 8 has no bcryptprimitives.dll, from which
 * Rust's std (since 1.78) imports ProcessPrng on Windows, so LoadLibrary of a Rust DLL fails there
 * with error 126. This stub exports ProcessPrng over advapi32's RtlGenRandom (SystemFunction036),
 * which Wine has. Built with mingw by tests/platforms/run.sh into the Wine run's folder. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    /* RtlGenRandom takes a ULONG length: fill larger requests in pieces. */
    while (length > 0) {
        ULONG piece = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, piece)) return FALSE;
        data += piece;
        length -= piece;
    }
    return TRUE;
}
