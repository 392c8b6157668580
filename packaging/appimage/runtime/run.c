/* Running AppRun: a child process with the AppImage environment variables,
 * termination signals passed on to it, and its exit status handed back. */
#include "runtime.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static const int forwarded_signals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
enum { FORWARDED_COUNT = sizeof forwarded_signals / sizeof forwarded_signals[0] };

static volatile sig_atomic_t apprun_pid;

static void forward_signal(int sig)
{
    if (apprun_pid > 0)
        kill((pid_t)apprun_pid, sig);
}

int make_private_tempdir(const char *prefix, char *out, size_t out_size)
{
    const char *tmp = getenv("TMPDIR");
    if (tmp == NULL || tmp[0] == '\0')
        tmp = "/tmp";
    if ((size_t)snprintf(out, out_size, "%s/%sXXXXXX", tmp, prefix) >= out_size) {
        rt_error("temporary directory name too long under '%s'", tmp);
        return -1;
    }
    if (mkdtemp(out) == NULL) { /* mkdtemp creates it with mode 0700 */
        rt_error("cannot create a temporary directory '%s': %s", out, strerror(errno));
        return -1;
    }
    return 0;
}

static int set_env(const char *name, const char *value)
{
    if (setenv(name, value, 1) != 0) {
        rt_error("cannot set %s: %s", name, strerror(errno));
        return -1;
    }
    return 0;
}

int run_apprun(const struct rt_context *ctx, const char *appdir)
{
    char apprun[4096];
    if ((size_t)snprintf(apprun, sizeof apprun, "%s/AppRun", appdir) >= sizeof apprun) {
        rt_error("path too long: '%s/AppRun'", appdir);
        return 127;
    }
    if (portable_apply(ctx) != 0)
        return 127;
    if (set_env("APPIMAGE", ctx->appimage_path) || set_env("APPDIR", appdir) ||
        set_env("ARGV0", ctx->argv0) || (ctx->owd[0] && set_env("OWD", ctx->owd)))
        return 127;
    char **argv = calloc((size_t)ctx->app_argc + 2, sizeof *argv);
    if (argv == NULL) {
        rt_error("out of memory");
        return 127;
    }
    argv[0] = apprun;
    for (int i = 0; i < ctx->app_argc; i++)
        argv[i + 1] = ctx->app_argv[i];

    /* Block the forwarded signals until apprun_pid is known, so none is lost. */
    sigset_t forwarded, previous;
    sigemptyset(&forwarded);
    struct sigaction forward = {.sa_handler = forward_signal, .sa_flags = SA_RESTART};
    struct sigaction saved[FORWARDED_COUNT];
    for (int i = 0; i < FORWARDED_COUNT; i++) {
        sigaddset(&forwarded, forwarded_signals[i]);
        sigaction(forwarded_signals[i], &forward, &saved[i]);
    }
    sigprocmask(SIG_BLOCK, &forwarded, &previous);
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        for (int i = 0; i < FORWARDED_COUNT; i++)
            signal(forwarded_signals[i], SIG_DFL);
        sigprocmask(SIG_SETMASK, &previous, NULL);
        execv(apprun, argv);
        fprintf(stderr, RT_NAME ": cannot execute '%s': %s\n", apprun, strerror(errno));
        _exit(127);
    }
    if (pid < 0) {
        rt_error("cannot start '%s': fork failed: %s", apprun, strerror(errno));
        sigprocmask(SIG_SETMASK, &previous, NULL);
        free(argv);
        return 127;
    }
    apprun_pid = pid;
    sigprocmask(SIG_SETMASK, &previous, NULL);

    int status = 0;
    pid_t waited;
    while ((waited = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
    apprun_pid = 0;
    for (int i = 0; i < FORWARDED_COUNT; i++)
        sigaction(forwarded_signals[i], &saved[i], NULL);
    free(argv);
    if (waited < 0) {
        rt_error("waiting for '%s' failed: %s", apprun, strerror(errno));
        return 1;
    }
    if (WIFSIGNALED(status))
        return 128 + WTERMSIG(status);
    return WEXITSTATUS(status);
}
