/* Pieces shared by the analysis sources; not part of the public API (the symbols still carry
 * the vt_an_ prefix because the library is linked statically into vtube and the tests). */
#ifndef VT_AN_INTERNAL_H
#define VT_AN_INTERNAL_H

#include <stddef.h>

/* dir + "/" + name in a new string (NULL when out of memory). */
char *vt_an_path_join(const char *dir, const char *name);

#endif
