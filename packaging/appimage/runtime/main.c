/* Entry point of the LapSurgie AppImage runtime: the --appimage-* flags
 * (only as the first argument), otherwise mount (or extract) and run AppRun. */
#include "runtime.h"

#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef LAPSURGIE_VERSION
#define LAPSURGIE_VERSION "unknown"
#endif

/* Reserved space that AppImage tools fill in the file after the build
 * (AppImageSpec, type 2): update information, signature, signing key and an
 * MD5 digest. `used` keeps them through the link; strip keeps them too. */
static const char update_information[1024] __attribute__((used, section(".upd_info"))) = {0};
static const char signature[1024] __attribute__((used, section(".sha256_sig"))) = {0};
static const char signature_key[8192] __attribute__((used, section(".sig_key"))) = {0};
static const char digest_md5[16] __attribute__((used, section(".digest_md5"))) = {0};

void rt_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs(RT_NAME ": error: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

bool env_flag(const char *name)
{
    const char *value = getenv(name);
    return value != NULL && value[0] != '\0' && strcmp(value, "0") != 0;
}

static const char *const flags_help[][2] = {
    {"--appimage-extract [PATTERN]",
     "extract the payload into ./squashfs-root; PATTERN is an fnmatch glob on the path\n"
     "      inside (e.g. 'usr/bin/*', '*.desktop'; '*' stops at '/', a match includes the\n"
     "      whole subtree)"},
    {"--appimage-extract-and-run [ARGS...]",
     "extract to a private temporary directory, run AppRun, delete it afterwards\n"
     "      (also APPIMAGE_EXTRACT_AND_RUN=1; NO_CLEANUP=1 keeps the directory)"},
    {"--appimage-mount", "mount the payload, print the mount point, serve until SIGINT/SIGTERM"},
    {"--appimage-offset", "print the offset of the squashfs payload in the file"},
    {"--appimage-portable-home",
     "create <this file>.home; while it exists, AppRun runs with HOME set to it"},
    {"--appimage-portable-config",
     "create <this file>.config; while it exists, AppRun runs with XDG_CONFIG_HOME set to it"},
    {"--appimage-updateinformation", "print the update information (.upd_info section)"},
    {"--appimage-updateinfo", "same as --appimage-updateinformation"},
    {"--appimage-signature", "print the signature (.sha256_sig section)"},
    {"--appimage-version", "print the version of this runtime"},
    {"--appimage-help", "print this help"},
};

static void print_flag_list(FILE *out)
{
    for (size_t i = 0; i < sizeof flags_help / sizeof flags_help[0]; i++)
        fprintf(out, "  %s\n      %s\n", flags_help[i][0], flags_help[i][1]);
}

static void print_help(const char *argv0)
{
    printf("Usage: %s [--appimage-FLAG | ARGS...]\n\n"
           "An AppImage (type 2): without a flag the embedded squashfs image is mounted with\n"
           "FUSE (or, when FUSE is unavailable, extracted) and its AppRun runs with ARGS.\n"
           "AppRun gets APPIMAGE, APPDIR, ARGV0 and OWD in its environment, and HOME or\n"
           "XDG_CONFIG_HOME when a portable <file>.home or <file>.config directory exists.\n"
           "TARGET_APPIMAGE=FILE makes this runtime operate on another AppImage.\n\n"
           "Flags (only as the first argument):\n",
           argv0);
    print_flag_list(stdout);
}

static int print_section(const char *path, const char *section)
{
    size_t size = 0;
    char *data = payload_read_section(path, section, &size);
    if (data == NULL)
        return 1;
    printf("%s\n", data); /* the contents are a NUL-padded string */
    free(data);
    return 0;
}

static int resolve_appimage_path(struct rt_context *ctx)
{
    const char *target = getenv("TARGET_APPIMAGE");
    const char *source = (target && target[0]) ? target : "/proc/self/exe";
    if (realpath(source, ctx->appimage_path) == NULL) {
        rt_error("cannot resolve the AppImage path '%s': %s", source, strerror(errno));
        return -1;
    }
    return 0;
}

static int extract_and_run(const struct rt_context *ctx)
{
    char dir[4096];
    if (make_private_tempdir("appimage_extracted_", dir, sizeof dir) != 0)
        return 1;
    if (extract_squashfs(ctx, dir, NULL, false, NULL) != 0) {
        remove_tree(dir);
        return 1;
    }
    int status = run_apprun(ctx, dir);
    if (env_flag("NO_CLEANUP"))
        fprintf(stderr, RT_NAME ": NO_CLEANUP is set, keeping '%s'\n", dir);
    else if (remove_tree(dir) != 0)
        rt_error("could not remove the extracted tree '%s' completely", dir);
    return status;
}

static int mount_and_run(const struct rt_context *ctx)
{
    char why[1536] = "";
    struct rt_mount *m = mount_start(ctx, why, sizeof why);
    if (m == NULL && why[0] == '\0')
        return 1;
    if (m == NULL) {
        fprintf(stderr, RT_NAME ": FUSE is unavailable (%s); falling back to extract-and-run\n",
                why);
        return extract_and_run(ctx);
    }
    int status = run_apprun(ctx, mount_point(m));
    mount_stop(m);
    return status;
}

static int mount_and_wait(const struct rt_context *ctx)
{
    char why[1536] = "";
    struct rt_mount *m = mount_start(ctx, why, sizeof why);
    if (m == NULL) {
        if (why[0] != '\0')
            rt_error("cannot mount '%s': %s", ctx->appimage_path, why);
        return 1;
    }
    printf("%s\n", mount_point(m));
    fflush(stdout);
    mount_wait_until_stopped(m);
    mount_stop(m);
    return 0;
}

static int handle_flag(struct rt_context *ctx, int argc, char **argv)
{
    const char *flag = argv[1];
    if (strcmp(flag, "--appimage-help") == 0) {
        print_help(ctx->argv0);
        return 0;
    }
    if (strcmp(flag, "--appimage-version") == 0) {
        printf("LapSurgie AppImage runtime %s (type 2; squashfuse %s, libfuse %d.%d)\n",
               LAPSURGIE_VERSION, PACKAGE_VERSION, FUSE_MAJOR_VERSION, FUSE_MINOR_VERSION);
        return 0;
    }
    if (resolve_appimage_path(ctx) != 0)
        return 1;
    if (strcmp(flag, "--appimage-offset") == 0) {
        uint64_t offset;
        if (payload_elf_size(ctx->appimage_path, &offset) != 0)
            return 1;
        printf("%llu\n", (unsigned long long)offset);
        return 0;
    }
    if (strcmp(flag, "--appimage-updateinformation") == 0 ||
        strcmp(flag, "--appimage-updateinfo") == 0)
        return print_section(ctx->appimage_path, ".upd_info");
    if (strcmp(flag, "--appimage-signature") == 0)
        return print_section(ctx->appimage_path, ".sha256_sig");
    if (strcmp(flag, "--appimage-portable-home") == 0)
        return portable_create(ctx, PORTABLE_HOME_SUFFIX);
    if (strcmp(flag, "--appimage-portable-config") == 0)
        return portable_create(ctx, PORTABLE_CONFIG_SUFFIX);

    bool known = strcmp(flag, "--appimage-extract") == 0 ||
                 strcmp(flag, "--appimage-extract-and-run") == 0 ||
                 strcmp(flag, "--appimage-mount") == 0;
    if (!known) {
        rt_error("unknown flag '%s'; the flags are:", flag);
        print_flag_list(stderr);
        return 1;
    }
    if (payload_locate(ctx->appimage_path, &ctx->payload_offset) != 0)
        return 1;
    if (strcmp(flag, "--appimage-extract") == 0) {
        const char *pattern = argc > 2 ? argv[2] : NULL;
        return extract_squashfs(ctx, "squashfs-root", pattern, true, "squashfs-root") == 0 ? 0 : 1;
    }
    if (strcmp(flag, "--appimage-mount") == 0)
        return mount_and_wait(ctx);
    ctx->app_argc = argc - 2; /* --appimage-extract-and-run ARGS... */
    ctx->app_argv = argv + 2;
    return extract_and_run(ctx);
}

int main(int argc, char **argv)
{
    static struct rt_context ctx;
    ctx.argv0 = argc > 0 ? argv[0] : "";
    if (getcwd(ctx.owd, sizeof ctx.owd) == NULL)
        ctx.owd[0] = '\0';
    ctx.app_argc = argc > 1 ? argc - 1 : 0;
    ctx.app_argv = argv + 1;

    if (argc > 1 && strncmp(argv[1], "--appimage-", 11) == 0)
        return handle_flag(&ctx, argc, argv);

    if (resolve_appimage_path(&ctx) != 0 ||
        payload_locate(ctx.appimage_path, &ctx.payload_offset) != 0)
        return 1;
    if (env_flag("APPIMAGE_EXTRACT_AND_RUN"))
        return extract_and_run(&ctx);
    return mount_and_run(&ctx);
}
