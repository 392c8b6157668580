/* LapSurgie AppImage type-2 runtime: the ELF program at the front of every
 * AppImage. It finds the squashfs image appended to itself, mounts it with
 * FUSE (or extracts it) and runs the AppRun inside.
 *
 * Every .c file includes this header first: squashfuse's config.h defines
 * _POSIX_C_SOURCE, which must come before any system header (features.h then
 * widens it for _GNU_SOURCE instead of clashing with it). */
#ifndef LAPSURGIE_APPIMAGE_RUNTIME_H
#define LAPSURGIE_APPIMAGE_RUNTIME_H

#include <squashfuse/ll.h>

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#define RT_NAME "lapsurgie-appimage-runtime"

/* The AppImage being operated on, and the invocation details AppRun needs. */
struct rt_context {
    char appimage_path[4096];   /* absolute path of the AppImage file */
    const char *argv0;          /* argv[0] exactly as invoked */
    char owd[4096];             /* working directory at start ("" if unknown) */
    uint64_t payload_offset;    /* where the squashfs image starts */
    int app_argc;               /* arguments for AppRun (argv[1..]) */
    char **app_argv;
};

/* ---- payload.c: the ELF image and its appended squashfs ---- */

/* Size of the ELF image in `path` (= offset of the payload); -1 on error. */
int payload_elf_size(const char *path, uint64_t *size_out);
/* payload_elf_size plus a check that "hsqs" starts there; -1 on error. */
int payload_locate(const char *path, uint64_t *offset_out);
/* Contents of the named ELF section, NUL-terminated (caller frees);
 * NULL on error (message printed). */
char *payload_read_section(const char *path, const char *section, size_t *size_out);
/* Opens the squashfs image of `path` at `offset` into `fs` (fd kept in fs->fd). */
int payload_open_squashfs(sqfs *fs, const char *path, uint64_t offset);
/* Human-readable text for a squashfuse error code. */
const char *payload_sqfs_strerror(sqfs_err err);

/* ---- extract.c ---- */

/* Extracts the entries whose path matches `pattern` (fnmatch; NULL = all)
 * into `dest_dir` (created if missing). With `verbose`, prints each path as
 * "<print_prefix>/<path>". Returns 0, or -1 with a message printed. */
int extract_squashfs(const struct rt_context *ctx, const char *dest_dir, const char *pattern,
                     bool verbose, const char *print_prefix);
/* Removes a directory tree (without following symlinks); -1 on error. */
int remove_tree(const char *path);

/* ---- mount.c ---- */

struct rt_mount;
/* Mounts the payload on a fresh private directory and starts serving it.
 * On failure returns NULL and writes a one-line reason into `why`, or leaves
 * `why` empty when the image itself is unreadable (error already printed). */
struct rt_mount *mount_start(const struct rt_context *ctx, char *why, size_t why_size);
const char *mount_point(const struct rt_mount *m);
/* Stops serving, unmounts and removes the mount point. */
void mount_stop(struct rt_mount *m);
/* Blocks until SIGINT/SIGTERM/SIGHUP/SIGQUIT or an external unmount. */
void mount_wait_until_stopped(struct rt_mount *m);

/* ---- run.c ---- */

/* Runs <appdir>/AppRun with the context's arguments and APPIMAGE, APPDIR,
 * ARGV0 and OWD set; forwards termination signals to it and returns its
 * exit status (128+signal if it was killed, 127 if it could not start). */
int run_apprun(const struct rt_context *ctx, const char *appdir);
/* Creates a private 0700 directory "$TMPDIR/<prefix>XXXXXX" (or /tmp). */
int make_private_tempdir(const char *prefix, char *out, size_t out_size);

/* ---- portable.c ---- */

#define PORTABLE_HOME_SUFFIX ".home"
#define PORTABLE_CONFIG_SUFFIX ".config"
/* Creates "<AppImage><suffix>" (an existing one is fine) and prints its path. */
int portable_create(const struct rt_context *ctx, const char *suffix);
/* HOME = "<AppImage>.home" and XDG_CONFIG_HOME = "<AppImage>.config" for
 * those that exist (one stderr line each); -1 on error (message printed). */
int portable_apply(const struct rt_context *ctx);

/* ---- main.c helpers shared by all ---- */
void rt_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* True when the variable is set, non-empty and not "0". */
bool env_flag(const char *name);

#endif
