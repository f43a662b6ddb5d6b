/* SUNDIALS symbol export macros for the CVODE subset compiled into an FMU's own library: nothing of
 * SUNDIALS is exported (the FMU exports only its FMI functions). SUNDIALS generates this header
 * with CMake; build.sh copies this one to sundials/sundials_export.h. */
#ifndef SUNDIALS_EXPORT_H
#define SUNDIALS_EXPORT_H

#define SUNDIALS_EXPORT
#define SUNDIALS_NO_EXPORT
#define SUNDIALS_DEPRECATED
#define SUNDIALS_DEPRECATED_EXPORT
#define SUNDIALS_DEPRECATED_NO_EXPORT

#endif /* SUNDIALS_EXPORT_H */
