/*
 * objsearch_shim.h: the error record shared by every objsearch C shim (pcl_shim.h, octomap_shim.h, ...).
 *
 * Every shim entry point returns an ObjsearchShimStatus; on failure it fills `err` (when not NULL) with the
 * status and a NUL-terminated message naming the problem. No C++ exception ever leaves a shim.
 */
#ifndef OBJSEARCH_SHIM_H
#define OBJSEARCH_SHIM_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Outcome of a shim call. */
typedef enum ObjsearchShimStatus {
  OBJSEARCH_SHIM_OK = 0,
  /** A file could not be opened, read or written. */
  OBJSEARCH_SHIM_IO = 1,
  /** A file was read but its content is not usable (bad header, truncated or corrupt data). */
  OBJSEARCH_SHIM_FORMAT = 2,
  /** An argument is out of its domain (a NULL pointer, mismatched sizes, a point outside a tree...). */
  OBJSEARCH_SHIM_INVALID_ARGUMENT = 3,
  /** The wrapped library threw an exception or reported a failure. */
  OBJSEARCH_SHIM_LIBRARY = 4,
  /** Anything else (e.g. out of memory). */
  OBJSEARCH_SHIM_INTERNAL = 5
} ObjsearchShimStatus;

/** Size of the message buffer in ObjsearchShimError. */
#define OBJSEARCH_SHIM_MESSAGE_LEN 1024

/** Error report filled by a failing call. */
typedef struct ObjsearchShimError {
  int32_t status;
  char message[OBJSEARCH_SHIM_MESSAGE_LEN];
} ObjsearchShimError;

#ifdef __cplusplus
}
#endif

#endif
