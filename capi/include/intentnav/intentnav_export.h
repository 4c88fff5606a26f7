/* INTENTNAV_API marks the C API; everything else in the shared library is hidden. */
#ifndef INTENTNAV_EXPORT_H
#define INTENTNAV_EXPORT_H

#if defined(_WIN32)
#if defined(INTENTNAV_STATIC)
#define INTENTNAV_API
#elif defined(INTENTNAV_BUILDING)
#define INTENTNAV_API __declspec(dllexport)
#else
#define INTENTNAV_API __declspec(dllimport)
#endif
#else
#define INTENTNAV_API __attribute__((visibility("default")))
#endif

#endif /* INTENTNAV_EXPORT_H */
