/*
 * The stress drivers' FMI 2 logger (fmi2CallbackLogger). It formats every message with vsnprintf
 * (so a wrong format/argument pair in the FMU would show up here, under valgrind too) and counts
 * what it saw in the fmi_stress_log that componentEnvironment points to. One log per instance,
 * used by one thread at a time: no locking.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

typedef struct {
    unsigned long long messages;
    unsigned long long at_error_or_worse;
    /* Messages whose instance name, category or text pointer was NULL. */
    unsigned long long null_fields;
    /* The last message, NUL-terminated, truncated to the buffer. */
    char last[512];
} fmi_stress_log;

void fmi_stress_logger(void *component_environment, const char *instance_name, int status,
                       const char *category, const char *message, ...) {
    fmi_stress_log *log = (fmi_stress_log *)component_environment;
    if (log == NULL) {
        return;
    }
    log->messages += 1;
    if (status >= 3) {
        log->at_error_or_worse += 1;
    }
    if (instance_name == NULL || category == NULL || message == NULL) {
        log->null_fields += 1;
        return;
    }
    char text[4096];
    va_list args;
    va_start(args, message);
    int n = vsnprintf(text, sizeof text, message, args);
    va_end(args);
    if (n < 0) {
        text[0] = '\0';
    }
    strncpy(log->last, text, sizeof log->last - 1);
    log->last[sizeof log->last - 1] = '\0';
}
