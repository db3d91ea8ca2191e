/* Linked into every executable of a build with AddressSanitizer (CMakeLists.txt), never into
 * a normal build: dlclose does nothing, so a shared object once loaded stays loaded until the
 * process ends.
 *
 * Why: LeakSanitizer looks for leaks at exit. A library unloaded before that (dlclose) takes
 * its globals with it, so what it still held through them looks leaked, and the allocation's
 * stack points into memory that is no longer mapped ("<unknown module>"), which no suppression
 * can name. Mesa's software GL driver (swrast_dri.so) is such a library: libGLX_mesa dlopens
 * it when VTK opens its render window's X display and dlcloses it when VTK closes the display,
 * leaving 240 bytes in 3 blocks behind on every render (tests/cli, tests/viz, batch, ...).
 * With the driver kept, those blocks are reachable from its globals and nothing is reported.
 * A leak in our code is still one: this hides no allocation, it only keeps libraries mapped.
 * (A known limit of the sanitizers: google/sanitizers issues 89 and 899.)
 *
 * The executable's definition comes first in the dynamic linker's search order, so every
 * library's call to dlclose lands here, ahead of glibc's (and of ASan's interceptor). */
int dlclose(void* handle) {
  (void)handle;
  return 0;
}
