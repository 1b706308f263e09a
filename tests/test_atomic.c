/* test_atomic.c — ps_afile: the new file or the old one, never a half-written one, and never a device or
 * pipe replaced by a plain file, a link broken, a planted link followed or the permission bits lost. */
#include "../core/atomic_file.h"
#include "testlib.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char dir[4096];

static const char *at(const char *name)
{
    static char buf[4][8192];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    fputs(text, f);
    fclose(f);
}

static int has(const char *path, const char *text)
{
    char buf[256] = "";
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    return strcmp(buf, text) == 0;
}

static int write_text(const char *path, const char *text, ps_error *err)
{
    ps_afile a;
    int rc = ps_afile_open(&a, path, err);
    if (rc)
        return rc;
    fputs(text, a.f);
    return ps_afile_commit(&a, err);
}

/* entries of dir whose name contains ".tmp." */
static int leftovers(void)
{
    int n = 0;
    DIR *d = opendir(dir);
    struct dirent *e;
    while (d && (e = readdir(d)))
        n += strstr(e->d_name, ".tmp.") != NULL;
    if (d)
        closedir(d);
    return n;
}

/* First, while this process's temporary serial still starts at 0: links planted under the temporary
 * names it will try are skipped (O_EXCL), never written through. */
static void planted_links(void)
{
    put(at("victim"), "precious");
    char mine[64]; /* the one name an earlier version used */
    snprintf(mine, sizeof mine, "out.tmp.%ld", (long)getpid());
    CHECK(symlink(at("victim"), at(mine)) == 0);
    for (int n = 0; n < 20; n++) {
        char name[64];
        snprintf(name, sizeof name, "out.tmp.%ld.%d", (long)getpid(), n);
        CHECK(symlink(at("victim"), at(name)) == 0);
    }
    ps_error err = {0};
    CHECK_OK(write_text(at("out"), "new", &err), &err);
    CHECK(has(at("out"), "new"));
    CHECK(has(at("victim"), "precious"));
    CHECK(leftovers() == 21); /* the planted links, untouched */
    unlink(at(mine));
    for (int n = 0; n < 20; n++) {
        char name[64];
        snprintf(name, sizeof name, "out.tmp.%ld.%d", (long)getpid(), n);
        struct stat st;
        CHECK(lstat(at(name), &st) == 0 && S_ISLNK(st.st_mode));
        unlink(at(name));
    }
}

static void regular_files(void)
{
    ps_error err = {0};
    mode_t old = umask(022);
    CHECK_OK(write_text(at("fresh"), "one", &err), &err);
    struct stat st;
    CHECK(stat(at("fresh"), &st) == 0 && (st.st_mode & 0777) == 0644); /* 0666 less the umask */
    umask(077);
    put(at("shared"), "old");
    chmod(at("shared"), 0664);
    CHECK_OK(write_text(at("shared"), "two", &err), &err);
    CHECK(stat(at("shared"), &st) == 0 && (st.st_mode & 0777) == 0664 && has(at("shared"), "two"));
    umask(old);
    /* abort: the old file stays, the temporary goes */
    ps_afile a;
    CHECK_OK(ps_afile_open(&a, at("shared"), &err), &err);
    fputs("half", a.f);
    ps_afile_abort(&a);
    CHECK(has(at("shared"), "two"));
    CHECK(leftovers() == 0);
}

static void links_followed(void)
{
    ps_error err = {0};
    put(at("target"), "old");
    chmod(at("target"), 0600);
    CHECK(symlink("target", at("link")) == 0);
    CHECK_OK(write_text(at("link"), "through", &err), &err);
    struct stat ls, st;
    CHECK(lstat(at("link"), &ls) == 0 && S_ISLNK(ls.st_mode));
    CHECK(stat(at("target"), &st) == 0 && (st.st_mode & 0777) == 0600 && has(at("target"), "through"));
    /* a link to nothing is replaced by the file */
    CHECK(symlink("nowhere", at("dangling")) == 0);
    CHECK_OK(write_text(at("dangling"), "here", &err), &err);
    CHECK(lstat(at("dangling"), &ls) == 0 && S_ISREG(ls.st_mode) && has(at("dangling"), "here"));
    CHECK(leftovers() == 0);
}

static void refused(void)
{
    ps_error err = {0};
    CHECK(mkdir(at("folder"), 0755) == 0);
    int rc = write_text(at("folder"), "x", &err);
    printf("  %s\n", err.msg);
    CHECK(rc == PS_EFAIL && strstr(err.msg, "folder") && strstr(err.msg, "directory"));
    rc = write_text(at("no/such/dir/file"), "x", &err);
    printf("  %s\n", err.msg);
    CHECK(rc == PS_EFAIL && strstr(err.msg, "no/such/dir/file"));
    CHECK(leftovers() == 0);
}

/* A FIFO is written in place: a reader gets the bytes, the FIFO stays a FIFO, nothing is left beside it. */
static void fifo(void)
{
    ps_error err = {0};
    CHECK(mkfifo(at("pipe"), 0644) == 0);
    pid_t pid = fork();
    if (pid == 0) { /* the reader: copies what arrives into a file (and gives up after 10 s) */
        alarm(10);
        FILE *in = fopen(at("pipe"), "rb"), *out = fopen(at("received"), "wb");
        int c;
        while (in && out && (c = fgetc(in)) != EOF)
            fputc(c, out);
        _exit(in && out && fclose(out) == 0 ? 0 : 1);
    }
    CHECK_OK(write_text(at("pipe"), "streamed", &err), &err);
    int status = 1;
    waitpid(pid, &status, 0);
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0 && has(at("received"), "streamed"));
    struct stat st;
    CHECK(lstat(at("pipe"), &st) == 0 && S_ISFIFO(st.st_mode));
    CHECK(leftovers() == 0);
    /* a reader that leaves at once: the write fails and says so (EPIPE; SIGPIPE ignored here) */
    signal(SIGPIPE, SIG_IGN);
    pid = fork();
    if (pid == 0) {
        alarm(10);
        FILE *in = fopen(at("pipe"), "rb");
        _exit(in && fclose(in) == 0 ? 0 : 1);
    }
    ps_afile a;
    int rc = ps_afile_open(&a, at("pipe"), &err);
    CHECK_OK(rc, &err);
    waitpid(pid, &status, 0);
    if (rc == PS_OK) {
        for (int i = 0; i < 100000; i++)
            fputs("more bytes than a pipe holds ", a.f);
        rc = ps_afile_commit(&a, &err);
        printf("  %s\n", err.msg);
        CHECK(rc == PS_EFAIL && strstr(err.msg, "pipe"));
    }
    signal(SIGPIPE, SIG_DFL);
}

/* Devices too; only when not root, where the old rename would have replaced /dev/null for everyone. */
static void devices(void)
{
    if (geteuid() == 0) {
        printf("  skipped as root (the FIFO case covers the same path)\n");
        return;
    }
    ps_error err = {0};
    CHECK_OK(write_text("/dev/null", "gone", &err), &err);
    struct stat st;
    CHECK(stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode));
    if (stat("/dev/full", &st) == 0 && S_ISCHR(st.st_mode)) {
        int rc = write_text("/dev/full", "no room", &err);
        printf("  %s\n", err.msg);
        CHECK(rc == PS_EFAIL && strstr(err.msg, "/dev/full"));
    }
}

/* A path naming an open descriptor is written through it, at its offset, as a shell redirection writes:
 * what the file held before stays, what is written to the descriptor after lands after it, the file is
 * not replaced; a descriptor not open or open only for reading is refused, and nothing is created. */
static void descriptors(void)
{
    ps_error err = {0};
    put(at("redirected"), "");
    int fd = open(at("redirected"), O_WRONLY | O_CLOEXEC);
    CHECK(fd > 2 && write(fd, "before ", 7) == 7);
    struct stat st0, st1;
    CHECK(stat(at("redirected"), &st0) == 0);
    char path[64];
    snprintf(path, sizeof path, "/dev/fd/%d", fd);
    CHECK_OK(write_text(path, "written ", &err), &err);
    snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    CHECK_OK(write_text(path, "twice ", &err), &err);
    CHECK(write(fd, "after", 5) == 5 && close(fd) == 0);
    CHECK(has(at("redirected"), "before written twice after"));
    CHECK(stat(at("redirected"), &st1) == 0 && st1.st_ino == st0.st_ino && leftovers() == 0);
    /* closed: refused by number, and /dev/fd/N is never created or replaced (as root it could be) */
    snprintf(path, sizeof path, "/dev/fd/%d", fd);
    int rc = write_text(path, "x", &err);
    printf("  %s\n", err.msg);
    CHECK(rc == PS_EFAIL && strstr(err.msg, path) && strstr(err.msg, "not open"));
    fd = open(at("redirected"), O_RDONLY | O_CLOEXEC);
    snprintf(path, sizeof path, "/dev/fd/%d", fd);
    rc = write_text(path, "x", &err);
    printf("  %s\n", err.msg);
    CHECK(rc == PS_EFAIL && strstr(err.msg, "reading only"));
    close(fd);
    CHECK(has(at("redirected"), "before written twice after"));
    /* with stdout closed, /dev/stdout is a link to nothing, which the ordinary rules would replace: for
     * root, the system's link itself. Refused, and the link stays (in a child, which may close its fd 1) */
    struct stat ls0, ls1;
    int linked = lstat("/dev/stdout", &ls0) == 0 && S_ISLNK(ls0.st_mode);
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        close(1);
        ps_error e = {0};
        _exit(write_text("/dev/stdout", "x", &e) == PS_EFAIL && strstr(e.msg, "descriptor 1 is not open") ? 0 : 1);
    }
    int status = 1;
    waitpid(pid, &status, 0);
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    CHECK(!linked || (lstat("/dev/stdout", &ls1) == 0 && S_ISLNK(ls1.st_mode) && ls1.st_ino == ls0.st_ino));
}

/* What a SIGINT handler does: the temporaries of writes still open go; a committed write is no longer
 * listed (its slot is reused: more writes than slots, then one left open is still found). */
static void pending_removed(void)
{
    ps_error err = {0};
    for (int i = 0; i < 100; i++)
        CHECK_OK(write_text(at("many"), "x", &err), &err);
    put(at("kept"), "old");
    ps_afile a;
    CHECK_OK(ps_afile_open(&a, at("kept"), &err), &err);
    fputs("interrupted", a.f);
    fflush(a.f);
    CHECK(leftovers() == 1);
    ps_afile_remove_pending();
    CHECK(leftovers() == 0);
    CHECK(ps_afile_commit(&a, &err) == PS_EFAIL); /* its temporary is gone: nothing half written lands */
    CHECK(has(at("kept"), "old") && has(at("many"), "x"));
    ps_afile_remove_pending(); /* nothing listed any more */
    CHECK(has(at("kept"), "old") && leftovers() == 0);
}

int main(void)
{
    const char *base = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/peakseg-atomic-XXXXXX", base && *base ? base : "/tmp");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    RUN(planted_links);
    RUN(regular_files);
    RUN(links_followed);
    RUN(refused);
    RUN(fifo);
    RUN(devices);
    RUN(descriptors);
    RUN(pending_removed);
    if (tl_remove_tree(dir) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
    TEST_END();
}
