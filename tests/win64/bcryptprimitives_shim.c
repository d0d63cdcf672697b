/*
 * A stand-in for Windows' bcryptprimitives.dll, for the Wine test run only.
 *
 * Rust's standard library on Windows (1.78+) takes random bytes from
 * ProcessPrng in bcryptprimitives.dll, which every Windows 10 and 11 system
 * has. Wine 8.0 (Debian 12) does not ship that DLL, so the test puts this
 * one next to the test master; it forwards to RtlGenRandom (advapi32's
 * SystemFunction036), which Wine has. It never goes into an FMU.
 */
#include <windows.h>
#include <ntsecapi.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        ULONG n = len > 0x40000000 ? 0x40000000 : (ULONG)len;
        if (!RtlGenRandom(data, n)) return FALSE;
        data += n;
        len -= n;
    }
    return TRUE;
}
