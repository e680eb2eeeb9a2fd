/*
 * The variadic half of the importer's FMI 2 logger (fmi2CallbackLogger).
 *
 * Stable Rust cannot define a C-variadic function, so this shim formats the message with
 * vsnprintf and hands the finished text to a non-variadic Rust function. That function is not
 * linked by name: componentEnvironment points to the instance's log sink, whose first member is
 * the pointer to the Rust forwarder (see logger.rs, struct LogSink, #[repr(C)]).
 *
 * Messages up to FMI2_IMPORT_STACK_BUFFER - 1 bytes are formatted on the stack (no allocation);
 * longer ones get one malloc of the exact size. Nothing here keeps state: it is reentrant and
 * thread-safe as long as vsnprintf is.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

#define FMI2_IMPORT_STACK_BUFFER 1024

typedef void (*fmi_import_forward_fn)(void *sink, const char *instance_name, int status,
                                       const char *category, const char *text, size_t len);

/* The head of the Rust LogSink (#[repr(C)]): only the first member is read here. */
typedef struct {
    fmi_import_forward_fn forward;
} fmi_import_sink_head;

void exofmu_fmi_import_logger(void *component_environment, const char *instance_name,
                               int status, const char *category, const char *message, ...) {
    fmi_import_sink_head *sink = (fmi_import_sink_head *)component_environment;
    if (sink == NULL || sink->forward == NULL) {
        return;
    }
    if (message == NULL) {
        sink->forward(sink, instance_name, status, category, "", 0);
        return;
    }

    char stack[FMI2_IMPORT_STACK_BUFFER];
    va_list args;
    va_start(args, message);
    va_list again;
    va_copy(again, args);
    int n = vsnprintf(stack, sizeof stack, message, args);
    va_end(args);

    if (n < 0) {
        static const char failed[] = "(fmi_import: the FMU's log message could not be formatted)";
        sink->forward(sink, instance_name, status, category, failed, sizeof failed - 1);
    } else if ((size_t)n < sizeof stack) {
        sink->forward(sink, instance_name, status, category, stack, (size_t)n);
    } else {
        char *heap = malloc((size_t)n + 1);
        if (heap == NULL) {
            /* Out of memory: forward the truncated text rather than nothing. */
            sink->forward(sink, instance_name, status, category, stack, sizeof stack - 1);
        } else {
            int m = vsnprintf(heap, (size_t)n + 1, message, again);
            size_t len = m < 0 ? 0 : ((size_t)m > (size_t)n ? (size_t)n : (size_t)m);
            sink->forward(sink, instance_name, status, category, heap, len);
            free(heap);
        }
    }
    va_end(again);
}
