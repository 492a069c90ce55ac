/* The importer side of fmi2CallbackLogger. The callback is variadic, which stable Rust cannot
 * define, so this shim formats the message with vsnprintf and hands the finished string to
 * Rust. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void fmi2_import_log_sink(void *environment, const char *instance, int status,
                          const char *category, const char *message);

void fmi2_import_logger(void *environment, const char *instance, int status,
                        const char *category, const char *format, ...) {
    char small[512];
    va_list args;
    va_start(args, format);
    int n = vsnprintf(small, sizeof small, format ? format : "", args);
    va_end(args);
    if (n < 0) {
        fmi2_import_log_sink(environment, instance, status, category, "(unformattable message)");
        return;
    }
    if ((size_t)n < sizeof small) {
        fmi2_import_log_sink(environment, instance, status, category, small);
        return;
    }
    char *big = malloc((size_t)n + 1);
    if (!big) {
        fmi2_import_log_sink(environment, instance, status, category, small);
        return;
    }
    va_start(args, format);
    vsnprintf(big, (size_t)n + 1, format, args);
    va_end(args);
    fmi2_import_log_sink(environment, instance, status, category, big);
    free(big);
}
