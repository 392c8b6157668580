/* Portable home and configuration (as the AppImage type-2 runtime has them):
 * a directory "<AppImage>.home" or "<AppImage>.config" next to the file
 * becomes AppRun's HOME or XDG_CONFIG_HOME, so settings travel with the
 * file (a USB stick, a cart's own partition). */
#include "runtime.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int portable_path(const struct rt_context *ctx, const char *suffix, char *out, size_t size)
{
    if ((size_t)snprintf(out, size, "%s%s", ctx->appimage_path, suffix) >= size) {
        rt_error("path too long: '%s%s'", ctx->appimage_path, suffix);
        return -1;
    }
    return 0;
}

int portable_create(const struct rt_context *ctx, const char *suffix)
{
    char dir[4096 + 16];
    if (portable_path(ctx, suffix, dir, sizeof dir) != 0)
        return 1;
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        rt_error("cannot create the portable directory '%s': %s", dir, strerror(errno));
        return 1;
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        rt_error("'%s' exists and is not a directory", dir);
        return 1;
    }
    printf("%s\n", dir);
    return 0;
}

/* Sets `variable` to "<AppImage><suffix>" when that directory exists. */
static int apply_one(const struct rt_context *ctx, const char *suffix, const char *variable)
{
    char dir[4096 + 16];
    if (portable_path(ctx, suffix, dir, sizeof dir) != 0)
        return -1;
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return 0;
    if (setenv(variable, dir, 1) != 0) {
        rt_error("cannot set %s: %s", variable, strerror(errno));
        return -1;
    }
    /* stderr: a tool's standard output stays its own. */
    fprintf(stderr, RT_NAME ": %s is the portable directory '%s'\n", variable, dir);
    return 0;
}

int portable_apply(const struct rt_context *ctx)
{
    if (apply_one(ctx, PORTABLE_HOME_SUFFIX, "HOME") != 0 ||
        apply_one(ctx, PORTABLE_CONFIG_SUFFIX, "XDG_CONFIG_HOME") != 0)
        return -1;
    return 0;
}
