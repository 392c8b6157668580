/* FUSE mode: the payload is served read-only by squashfuse's low-level
 * operations from a thread of this process, mounted on a private directory.
 * The main thread runs AppRun meanwhile (run.c), then calls mount_stop(). */
#include "runtime.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

struct rt_mount {
    sqfs_ll *ll;
    struct fuse_session *session;
    pthread_t server;
    atomic_bool server_ended;
    atomic_bool notify_main; /* --appimage-mount: wake the main thread on end */
    char mountpoint[4096];
};

static void *serve(void *arg)
{
    struct rt_mount *m = arg;
    sigset_t wake; /* everything else stays blocked, see mount_start() */
    sigemptyset(&wake);
    sigaddset(&wake, SIGUSR2);
    pthread_sigmask(SIG_UNBLOCK, &wake, NULL);
    fuse_session_loop(m->session);
    atomic_store(&m->server_ended, true);
    if (atomic_load(&m->notify_main))
        kill(getpid(), SIGUSR1);
    return NULL;
}

static void ignore_signal(int sig)
{
    (void)sig; /* only there to interrupt the server's read() */
}

/* libfuse3 mounts through the setuid fusermount3 unless we are root. */
static bool have_fusermount3(void)
{
    const char *path = getenv("PATH");
    char dirs[8192];
    snprintf(dirs, sizeof dirs, "/usr/bin:/bin:%s", path ? path : "");
    for (char *save = NULL, *dir = strtok_r(dirs, ":", &save); dir;
         dir = strtok_r(NULL, ":", &save)) {
        char candidate[4096];
        snprintf(candidate, sizeof candidate, "%s/fusermount3", dir);
        if (access(candidate, X_OK) == 0)
            return true;
    }
    return false;
}

/* Runs fuse_session_new + fuse_session_mount with stderr captured, so that
 * libfuse's and fusermount3's complaints become part of one message. */
static int mount_capturing_stderr(struct rt_mount *m, struct fuse_args *args,
                                  const struct fuse_lowlevel_ops *ops, char *why, size_t why_size)
{
    int saved = dup(STDERR_FILENO);
    int capture = memfd_create("fuse-mount-log", MFD_CLOEXEC);
    if (saved >= 0 && capture >= 0)
        dup2(capture, STDERR_FILENO);
    int rc = -1;
    m->session = fuse_session_new(args, ops, sizeof *ops, m->ll);
    if (m->session == NULL)
        snprintf(why, why_size, "fuse_session_new failed");
    else if (fuse_session_mount(m->session, m->mountpoint) != 0)
        snprintf(why, why_size, "mounting on '%s' failed", m->mountpoint);
    else
        rc = 0;
    if (saved >= 0 && capture >= 0) {
        dup2(saved, STDERR_FILENO);
        char log[1024] = "";
        ssize_t n = pread(capture, log, sizeof log - 1, 0);
        log[n > 0 ? n : 0] = '\0';
        for (char *c = log; *c; c++)
            if (*c == '\n')
                *c = (c[1] != '\0') ? ';' : '\0';
        if (rc != 0 && log[0] != '\0') {
            size_t len = strlen(why);
            snprintf(why + len, why_size - len, ": %s", log);
        } else if (log[0] != '\0') {
            fprintf(stderr, "%s\n", log);
        }
    }
    if (saved >= 0)
        close(saved);
    if (capture >= 0)
        close(capture);
    return rc;
}

static void fill_operations(struct fuse_lowlevel_ops *ops)
{
    memset(ops, 0, sizeof *ops);
    ops->getattr = sqfs_ll_op_getattr;
    ops->opendir = sqfs_ll_op_opendir;
    ops->releasedir = sqfs_ll_op_releasedir;
    ops->readdir = sqfs_ll_op_readdir;
    ops->lookup = sqfs_ll_op_lookup;
    ops->open = sqfs_ll_op_open;
    ops->create = sqfs_ll_op_create;
    ops->release = sqfs_ll_op_release;
    ops->read = sqfs_ll_op_read;
    ops->readlink = sqfs_ll_op_readlink;
    ops->listxattr = sqfs_ll_op_listxattr;
    ops->getxattr = sqfs_ll_op_getxattr;
    ops->forget = sqfs_ll_op_forget;
    ops->statfs = stfs_ll_op_statfs;
}

/* "Test App-x86_64.AppImage" -> "Test_A": short, and safe in mount tables. */
static void short_safe_name(const char *appimage_path, char *out, size_t out_size)
{
    char copy[4096];
    snprintf(copy, sizeof copy, "%s", appimage_path);
    const char *base = basename(copy);
    size_t i = 0;
    for (; base[i] && i < 6 && i + 1 < out_size; i++) {
        char c = base[i];
        bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '.' || c == '-' || c == '_';
        out[i] = ok ? c : '_';
    }
    out[i] = '\0';
}

struct rt_mount *mount_start(const struct rt_context *ctx, char *why, size_t why_size)
{
    /* A user mounts through the setuid fusermount3, which opens /dev/fuse
     * itself: the device need only exist. Root opens it directly. */
    int needed_access = geteuid() == 0 ? (R_OK | W_OK) : F_OK;
    if (access("/dev/fuse", needed_access) != 0) {
        snprintf(why, why_size, "/dev/fuse is not usable: %s", strerror(errno));
        return NULL;
    }
    if (geteuid() != 0 && !have_fusermount3()) {
        snprintf(why, why_size, "fusermount3 not found in /usr/bin, /bin or PATH");
        return NULL;
    }
    struct rt_mount *m = calloc(1, sizeof *m);
    char name[16], prefix[32];
    short_safe_name(ctx->appimage_path, name, sizeof name);
    snprintf(prefix, sizeof prefix, ".mount_%s", name);
    if (m == NULL || make_private_tempdir(prefix, m->mountpoint, sizeof m->mountpoint) != 0) {
        snprintf(why, why_size, "cannot create a mount point directory");
        free(m);
        return NULL;
    }
    m->ll = calloc(1, sizeof *m->ll);
    if (m->ll == NULL || payload_open_squashfs(&m->ll->fs, ctx->appimage_path,
                                               ctx->payload_offset) != 0) {
        why[0] = '\0'; /* a bad image, not a FUSE problem: already reported */
        goto fail;
    }
    if (sqfs_ll_init(m->ll) != SQFS_OK) {
        snprintf(why, why_size, "squashfuse could not index the image");
        goto fail;
    }
    char options[512];
    snprintf(options, sizeof options, "ro,nodev,nosuid,fsname=%s,subtype=lapsurgie-appimage",
             name[0] ? name : "appimage");
    char *argv[] = {RT_NAME, "-o", options, NULL};
    struct fuse_args args = FUSE_ARGS_INIT(3, argv);
    struct fuse_lowlevel_ops ops;
    fill_operations(&ops);
    int rc = mount_capturing_stderr(m, &args, &ops, why, why_size);
    fuse_opt_free_args(&args);
    if (rc != 0)
        goto fail;
    /* AppRun and everything it starts must not hold the FUSE connection. */
    int fd = fuse_session_fd(m->session);
    fcntl(fd, F_SETFD, fcntl(fd, F_GETFD) | FD_CLOEXEC);

    /* The server thread takes no signals: the main thread forwards them. */
    struct sigaction wake = {.sa_handler = ignore_signal};
    sigaction(SIGUSR2, &wake, NULL);
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    int err = pthread_create(&m->server, NULL, serve, m);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (err != 0) {
        snprintf(why, why_size, "cannot start the FUSE server thread: %s", strerror(err));
        fuse_session_unmount(m->session);
        goto fail;
    }
    return m;
fail:
    if (m->session)
        fuse_session_destroy(m->session);
    rmdir(m->mountpoint);
    free(m->ll); /* half-initialised; the process falls back or exits */
    free(m);
    return NULL;
}

const char *mount_point(const struct rt_mount *m)
{
    return m->mountpoint;
}

/* Lazy unmount: processes that still use the image keep it until they
 * let go, then the kernel ends the connection and the server returns. */
static void unmount_lazily(const char *mountpoint)
{
    if (umount2(mountpoint, MNT_DETACH) == 0)
        return;
    if (geteuid() == 0) {
        rt_error("cannot unmount '%s': %s", mountpoint, strerror(errno));
        return;
    }
    pid_t pid = fork();
    if (pid == 0) {
        execlp("fusermount3", "fusermount3", "-u", "-z", "-q", "--", mountpoint, (char *)NULL);
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status))
        rt_error("cannot unmount '%s' with fusermount3 -u", mountpoint);
}

void mount_stop(struct rt_mount *m)
{
    unmount_lazily(m->mountpoint);
    struct timespec deadline;
    clock_gettime(CLOCK_REALTIME, &deadline);
    deadline.tv_sec += 3;
    if (pthread_timedjoin_np(m->server, NULL, &deadline) != 0) {
        fprintf(stderr, RT_NAME ": '%s' is still in use by background processes; they lose "
                        "access to it now\n", m->mountpoint);
        fuse_session_exit(m->session);
        for (;;) {
            pthread_kill(m->server, SIGUSR2);
            clock_gettime(CLOCK_REALTIME, &deadline);
            deadline.tv_nsec += 100 * 1000 * 1000;
            if (deadline.tv_nsec >= 1000000000L) {
                deadline.tv_sec++;
                deadline.tv_nsec -= 1000000000L;
            }
            if (pthread_timedjoin_np(m->server, NULL, &deadline) == 0)
                break;
        }
    }
    fuse_session_destroy(m->session); /* closes the connection (mount already gone) */
    if (rmdir(m->mountpoint) != 0)
        rt_error("cannot remove the mount point '%s': %s", m->mountpoint, strerror(errno));
    sqfs_ll_destroy(m->ll);
    close(m->ll->fs.fd);
    free(m->ll);
    free(m);
}

void mount_wait_until_stopped(struct rt_mount *m)
{
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    sigaddset(&set, SIGQUIT);
    sigaddset(&set, SIGUSR1);
    pthread_sigmask(SIG_BLOCK, &set, NULL);
    atomic_store(&m->notify_main, true);
    if (atomic_load(&m->server_ended))
        return; /* unmounted from outside before we started waiting */
    int sig = 0;
    sigwait(&set, &sig);
}
