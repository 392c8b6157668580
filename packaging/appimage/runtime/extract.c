/* Extraction of the squashfs payload into a directory, with squashfuse's
 * traversal API: directories, regular files (contents, permission bits,
 * mtime), symlinks (as links, never followed), hard links, FIFOs. */
#include "runtime.h"

#include <errno.h>
#include <fcntl.h>
#include <fnmatch.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { COPY_CHUNK = 256 * 1024 };

struct deferred_dir {  /* modes are applied last, so read-only dirs can be filled */
    char *path;
    mode_t mode;
    time_t mtime;
};

struct hard_link {
    uint32_t inode_number;
    char *path;
};

struct extraction {
    sqfs *fs;
    const char *image_path;
    char *buffer;
    struct deferred_dir *dirs;
    size_t dir_count, dir_cap;
    struct hard_link *links;
    size_t link_count, link_cap;
    char last_parent[4096];  /* last directory known to exist, to skip lstat()s */
};

static void *grow(void *array, size_t *cap, size_t elem_size)
{
    size_t new_cap = *cap ? *cap * 2 : 64;
    void *p = realloc(array, new_cap * elem_size);
    if (p == NULL) {
        rt_error("out of memory while extracting");
        exit(1);
    }
    *cap = new_cap;
    return p;
}

/* A hostile image could name an entry ".." to escape the target directory. */
static bool path_is_safe(const char *rel)
{
    for (const char *c = rel; *c;) {
        size_t len = strcspn(c, "/");
        if (len == 0 || (len == 1 && c[0] == '.') || (len == 2 && c[0] == '.' && c[1] == '.'))
            return false;
        c += len;
        if (*c == '/')
            c++;
    }
    return *rel != '\0';
}

/* Creates the missing parent directories of `full` below `dest`; an existing
 * non-directory (e.g. a symlink planted earlier) is refused, not followed. */
static int make_parents(struct extraction *ex, const char *dest, const char *full)
{
    const char *slash = strrchr(full, '/');
    size_t parent_len = (size_t)(slash - full);
    if (parent_len <= strlen(dest))
        return 0; /* a top-level entry: dest itself exists */
    if (parent_len < sizeof ex->last_parent && strlen(ex->last_parent) == parent_len &&
        strncmp(ex->last_parent, full, parent_len) == 0)
        return 0;
    char path[4096];
    snprintf(path, sizeof path, "%.*s", (int)parent_len, full);
    for (char *p = path + strlen(dest) + 1;; p++) {
        char saved = *p;
        if (saved != '/' && saved != '\0')
            continue;
        *p = '\0';
        struct stat st;
        if (mkdir(path, 0755) != 0 && errno != EEXIST) {
            rt_error("cannot create directory '%s': %s", path, strerror(errno));
            return -1;
        }
        if (lstat(path, &st) != 0 || !S_ISDIR(st.st_mode)) {
            rt_error("cannot extract into '%s': it exists and is not a directory", path);
            return -1;
        }
        *p = saved;
        if (saved == '\0')
            break;
    }
    snprintf(ex->last_parent, sizeof ex->last_parent, "%s", path);
    return 0;
}

/* Replaces whatever non-directory is at `path` (extracting over an old tree). */
static int clear_target(const char *path)
{
    struct stat st;
    if (lstat(path, &st) == 0 && !S_ISDIR(st.st_mode) && unlink(path) != 0) {
        rt_error("cannot replace '%s': %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

static int write_all(int fd, const char *data, size_t size)
{
    while (size > 0) {
        ssize_t n = write(fd, data, size);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            return -1;
        data += n;
        size -= (size_t)n;
    }
    return 0;
}

static int extract_regular(struct extraction *ex, sqfs_inode *inode, const char *full,
                           const char *rel)
{
    uint32_t number = inode->base.inode_number;
    if (inode->nlink > 1) {
        for (size_t i = 0; i < ex->link_count; i++)
            if (ex->links[i].inode_number == number && link(ex->links[i].path, full) == 0)
                return 0;
    }
    int fd = open(full, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (fd < 0) {
        rt_error("cannot create '%s': %s", full, strerror(errno));
        return -1;
    }
    uint64_t total = inode->xtra.reg.file_size;
    for (uint64_t pos = 0; pos < total;) {
        sqfs_off_t chunk = (sqfs_off_t)(total - pos < COPY_CHUNK ? total - pos : COPY_CHUNK);
        sqfs_err err = sqfs_read_range(ex->fs, inode, (sqfs_off_t)pos, &chunk, ex->buffer);
        if (err != SQFS_OK || chunk <= 0) {
            rt_error("cannot read '%s' from the squashfs image in '%s' at file offset %llu: %s",
                     rel, ex->image_path, (unsigned long long)pos,
                     err != SQFS_OK ? payload_sqfs_strerror(err) : "unexpected end of data");
            close(fd);
            return -1;
        }
        if (write_all(fd, ex->buffer, (size_t)chunk) != 0) {
            rt_error("cannot write '%s': %s", full, strerror(errno));
            close(fd);
            return -1;
        }
        pos += (uint64_t)chunk;
    }
    /* setuid/setgid bits are dropped: an extracted tree is not an install. */
    struct timespec times[2] = {{.tv_nsec = UTIME_OMIT}, {.tv_sec = inode->base.mtime}};
    if (fchmod(fd, inode->base.mode & 01777) != 0 || futimens(fd, times) != 0 || close(fd) != 0) {
        rt_error("cannot finish '%s': %s", full, strerror(errno));
        return -1;
    }
    if (inode->nlink > 1) {
        if (ex->link_count == ex->link_cap)
            ex->links = grow(ex->links, &ex->link_cap, sizeof *ex->links);
        ex->links[ex->link_count++] = (struct hard_link){number, strdup(full)};
    }
    return 0;
}

static int extract_symlink(struct extraction *ex, sqfs_inode *inode, const char *full,
                           const char *rel)
{
    size_t size = 0;
    sqfs_err err = sqfs_readlink(ex->fs, inode, NULL, &size);
    char *target = err == SQFS_OK ? malloc(size) : NULL; /* size counts the NUL */
    if (target == NULL || (err = sqfs_readlink(ex->fs, inode, target, &size)) != SQFS_OK) {
        rt_error("cannot read the symlink '%s' in '%s': %s", rel, ex->image_path,
                 payload_sqfs_strerror(err));
        free(target);
        return -1;
    }
    int rc = symlink(target, full);
    if (rc != 0)
        rt_error("cannot create symlink '%s' -> '%s': %s", full, target, strerror(errno));
    free(target);
    struct timespec times[2] = {{.tv_nsec = UTIME_OMIT}, {.tv_sec = inode->base.mtime}};
    if (rc == 0)
        utimensat(AT_FDCWD, full, times, AT_SYMLINK_NOFOLLOW); /* cosmetic only */
    return rc;
}

static int extract_directory(struct extraction *ex, sqfs_inode *inode, const char *full)
{
    struct stat st;
    if (mkdir(full, 0700) != 0 && (errno != EEXIST || lstat(full, &st) != 0 || !S_ISDIR(st.st_mode))) {
        rt_error("cannot create directory '%s': %s", full,
                 errno == EEXIST ? "a non-directory is in the way" : strerror(errno));
        return -1;
    }
    if (ex->dir_count == ex->dir_cap)
        ex->dirs = grow(ex->dirs, &ex->dir_cap, sizeof *ex->dirs);
    ex->dirs[ex->dir_count++] =
        (struct deferred_dir){strdup(full), inode->base.mode & 01777, inode->base.mtime};
    return 0;
}

static int extract_entry(struct extraction *ex, const char *dest, const char *rel,
                         sqfs_inode_id id)
{
    char full[4096];
    if ((size_t)snprintf(full, sizeof full, "%s/%s", dest, rel) >= sizeof full) {
        rt_error("path too long: '%s/%s'", dest, rel);
        return -1;
    }
    sqfs_inode inode;
    sqfs_err err = sqfs_inode_get(ex->fs, &inode, id);
    if (err != SQFS_OK) {
        rt_error("cannot read the inode of '%s' in '%s': %s", rel, ex->image_path,
                 payload_sqfs_strerror(err));
        return -1;
    }
    if (make_parents(ex, dest, full) != 0)
        return -1;
    switch (inode.base.inode_type) {
    case SQUASHFS_DIR_TYPE:
    case SQUASHFS_LDIR_TYPE:
        return extract_directory(ex, &inode, full);
    case SQUASHFS_REG_TYPE:
    case SQUASHFS_LREG_TYPE:
        return clear_target(full) == 0 ? extract_regular(ex, &inode, full, rel) : -1;
    case SQUASHFS_SYMLINK_TYPE:
    case SQUASHFS_LSYMLINK_TYPE:
        return clear_target(full) == 0 ? extract_symlink(ex, &inode, full, rel) : -1;
    case SQUASHFS_FIFO_TYPE:
    case SQUASHFS_LFIFO_TYPE:
        if (clear_target(full) != 0 || mkfifo(full, inode.base.mode & 0777) != 0) {
            rt_error("cannot create FIFO '%s': %s", full, strerror(errno));
            return -1;
        }
        return 0;
    default:
        fprintf(stderr, RT_NAME ": skipping '%s': device nodes and sockets are not extracted\n",
                rel);
        return 0;
    }
}

static void apply_directory_modes(struct extraction *ex)
{
    /* Deepest first, so a parent's mode cannot block its children. */
    for (size_t i = ex->dir_count; i-- > 0;) {
        struct deferred_dir *d = &ex->dirs[i];
        struct timespec times[2] = {{.tv_nsec = UTIME_OMIT}, {.tv_sec = d->mtime}};
        if (chmod(d->path, d->mode) != 0 || utimensat(AT_FDCWD, d->path, times, 0) != 0)
            fprintf(stderr, RT_NAME ": warning: cannot set mode/time of '%s': %s\n", d->path,
                    strerror(errno));
        free(d->path);
    }
    for (size_t i = 0; i < ex->link_count; i++)
        free(ex->links[i].path);
}

int extract_squashfs(const struct rt_context *ctx, const char *dest_dir, const char *pattern,
                     bool verbose, const char *print_prefix)
{
    sqfs fs;
    if (payload_open_squashfs(&fs, ctx->appimage_path, ctx->payload_offset) != 0)
        return -1;
    if (mkdir(dest_dir, 0755) != 0 && errno != EEXIST) {
        rt_error("cannot create directory '%s': %s", dest_dir, strerror(errno));
        return -1;
    }
    struct extraction ex = {.fs = &fs, .image_path = ctx->appimage_path};
    ex.buffer = malloc(COPY_CHUNK);
    sqfs_traverse trv;
    sqfs_err err = ex.buffer ? sqfs_traverse_open(&trv, &fs, sqfs_inode_root(&fs)) : SQFS_ERR;
    if (err != SQFS_OK) {
        rt_error("cannot read the root directory of the squashfs image in '%s': %s",
                 ctx->appimage_path, payload_sqfs_strerror(err));
        return -1;
    }
    int rc = 0;
    while (rc == 0 && sqfs_traverse_next(&trv, &err)) {
        if (trv.dir_end)
            continue;
        if (!path_is_safe(trv.path)) {
            rt_error("refusing unsafe path '%s' in the squashfs image of '%s'", trv.path,
                     ctx->appimage_path);
            rc = -1;
            break;
        }
        /* As the official runtime: '*' stops at '/', a match covers a whole subtree. */
        if (pattern && fnmatch(pattern, trv.path, FNM_PATHNAME | FNM_LEADING_DIR) != 0)
            continue;
        rc = extract_entry(&ex, dest_dir, trv.path, trv.entry.inode);
        if (rc == 0 && verbose)
            printf("%s/%s\n", print_prefix, trv.path);
    }
    if (rc == 0 && err != SQFS_OK) {
        rt_error("cannot list the squashfs image in '%s' (offset %llu): %s", ctx->appimage_path,
                 (unsigned long long)ctx->payload_offset, payload_sqfs_strerror(err));
        rc = -1;
    }
    sqfs_traverse_close(&trv);
    apply_directory_modes(&ex);
    free(ex.dirs);
    free(ex.links);
    free(ex.buffer);
    sqfs_destroy(&fs);
    close(fs.fd);
    fflush(stdout);
    return rc;
}

/* remove_tree: first make every directory writable (the image may have
 * read-only ones), then delete depth-first without following symlinks. */
static int make_dir_writable(const char *path, const struct stat *st, int type, struct FTW *f)
{
    (void)f;
    if (type == FTW_D)
        chmod(path, (st->st_mode & 07777) | S_IRWXU);
    return 0;
}

static int remove_entry(const char *path, const struct stat *st, int type, struct FTW *f)
{
    (void)st;
    (void)f;
    if ((type == FTW_DP ? rmdir(path) : unlink(path)) != 0) {
        rt_error("cannot remove '%s': %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

int remove_tree(const char *path)
{
    nftw(path, make_dir_writable, 32, FTW_PHYS);
    return nftw(path, remove_entry, 32, FTW_PHYS | FTW_DEPTH) == 0 ? 0 : -1;
}
