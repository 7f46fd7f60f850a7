/*
 * A variadic fmi2CallbackLogger for fmi2-export's test driver. Stable Rust
 * cannot define a C-variadic function, so this shim formats the message and
 * hands the result to a Rust sink. The sink's function pointer is the first
 * member of the object that componentEnvironment points to.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*rfmi_sink)(void *env, const char *instance, unsigned int status,
                          const char *category, const char *message);

void rfmi_capture_logger(void *env, const char *instance, unsigned int status,
                         const char *category, const char *format, ...) {
    char fixed[1024];
    char *text = fixed;
    va_list args;
    int n;

    if (env == NULL || format == NULL) {
        return;
    }
    va_start(args, format);
    n = vsnprintf(fixed, sizeof fixed, format, args);
    va_end(args);
    if (n < 0) {
        return;
    }
    if ((size_t)n >= sizeof fixed) {
        text = malloc((size_t)n + 1);
        if (text == NULL) {
            return;
        }
        va_start(args, format);
        vsnprintf(text, (size_t)n + 1, format, args);
        va_end(args);
    }
    (*(rfmi_sink *)env)(env, instance, status, category, text);
    if (text != fixed) {
        free(text);
    }
}
