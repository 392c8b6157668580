/* The AppImage file layout: an ELF executable (this runtime) immediately
 * followed by a squashfs image. The ELF's own end is where its section header
 * table ends (strip and the linker put it last), so that is the payload
 * offset. Sections are read from the file, not from memory, so the same code
 * works on another AppImage (TARGET_APPIMAGE). */
#include "runtime.h"

#include <elf.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Reads exactly `size` bytes at `offset`; -1 with errno (0 = short file). */
static int read_exact(int fd, void *buf, size_t size, uint64_t offset)
{
    size_t done = 0;
    while (done < size) {
        ssize_t n = pread(fd, (char *)buf + done, size - done, (off_t)(offset + done));
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            if (n == 0)
                errno = 0;
            return -1;
        }
        done += (size_t)n;
    }
    return 0;
}

static const char *read_error_text(void)
{
    return errno == 0 ? "file ends before that" : strerror(errno);
}

/* The parts of the ELF header and section table we need, class-neutral. */
struct elf_layout {
    uint64_t shoff;
    uint16_t shnum, shentsize, shstrndx;
    bool is64;
};

struct elf_section {
    uint32_t name;
    uint32_t type;
    uint64_t offset, size;
};

static int read_elf_layout(int fd, const char *path, struct elf_layout *out)
{
    unsigned char ident[EI_NIDENT];
    if (read_exact(fd, ident, sizeof ident, 0) != 0) {
        rt_error("cannot read the ELF header of '%s': %s", path, read_error_text());
        return -1;
    }
    if (memcmp(ident, ELFMAG, SELFMAG) != 0) {
        rt_error("'%s' is not an ELF file (no \\177ELF at offset 0)", path);
        return -1;
    }
    if (ident[EI_DATA] != ELFDATA2LSB) {
        rt_error("'%s': only little-endian ELF runtimes are supported", path);
        return -1;
    }
    if (ident[EI_CLASS] == ELFCLASS64) {
        Elf64_Ehdr eh;
        if (read_exact(fd, &eh, sizeof eh, 0) != 0) {
            rt_error("cannot read the ELF64 header of '%s': %s", path, read_error_text());
            return -1;
        }
        *out = (struct elf_layout){eh.e_shoff, eh.e_shnum, eh.e_shentsize, eh.e_shstrndx, true};
    } else if (ident[EI_CLASS] == ELFCLASS32) {
        Elf32_Ehdr eh;
        if (read_exact(fd, &eh, sizeof eh, 0) != 0) {
            rt_error("cannot read the ELF32 header of '%s': %s", path, read_error_text());
            return -1;
        }
        *out = (struct elf_layout){eh.e_shoff, eh.e_shnum, eh.e_shentsize, eh.e_shstrndx, false};
    } else {
        rt_error("'%s': unknown ELF class %u", path, ident[EI_CLASS]);
        return -1;
    }
    size_t want = out->is64 ? sizeof(Elf64_Shdr) : sizeof(Elf32_Shdr);
    if (out->shnum == 0 || out->shentsize < want) {
        rt_error("'%s' has no usable section header table (e_shnum %u, e_shentsize %u)", path,
                 out->shnum, out->shentsize);
        return -1;
    }
    return 0;
}

static int read_section(int fd, const char *path, const struct elf_layout *lay, unsigned index,
                        struct elf_section *out)
{
    uint64_t at = lay->shoff + (uint64_t)index * lay->shentsize;
    if (lay->is64) {
        Elf64_Shdr sh;
        if (read_exact(fd, &sh, sizeof sh, at) != 0)
            goto fail;
        *out = (struct elf_section){sh.sh_name, sh.sh_type, sh.sh_offset, sh.sh_size};
    } else {
        Elf32_Shdr sh;
        if (read_exact(fd, &sh, sizeof sh, at) != 0)
            goto fail;
        *out = (struct elf_section){sh.sh_name, sh.sh_type, sh.sh_offset, sh.sh_size};
    }
    return 0;
fail:
    rt_error("cannot read section header %u of '%s' at offset %llu: %s", index, path,
             (unsigned long long)at, read_error_text());
    return -1;
}

static int open_readonly(const char *path)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        rt_error("cannot open '%s': %s", path, strerror(errno));
    return fd;
}

int payload_elf_size(const char *path, uint64_t *size_out)
{
    int fd = open_readonly(path);
    if (fd < 0)
        return -1;
    struct elf_layout lay;
    int rc = read_elf_layout(fd, path, &lay);
    uint64_t end = lay.shoff + (uint64_t)lay.shnum * lay.shentsize;
    /* A section placed after the table would also belong to the ELF. */
    for (unsigned i = 0; rc == 0 && i < lay.shnum; i++) {
        struct elf_section sec;
        rc = read_section(fd, path, &lay, i, &sec);
        if (rc == 0 && sec.type != SHT_NOBITS && sec.offset + sec.size > end)
            end = sec.offset + sec.size;
    }
    close(fd);
    if (rc == 0)
        *size_out = end;
    return rc;
}

int payload_locate(const char *path, uint64_t *offset_out)
{
    uint64_t offset;
    if (payload_elf_size(path, &offset) != 0)
        return -1;
    int fd = open_readonly(path);
    if (fd < 0)
        return -1;
    unsigned char magic[4];
    int rc = read_exact(fd, magic, sizeof magic, offset);
    close(fd);
    if (rc != 0) {
        rt_error("no squashfs payload in '%s': cannot read at offset %llu (end of the ELF "
                 "runtime): %s",
                 path, (unsigned long long)offset,
                 errno == 0 ? "the file ends there, nothing is appended" : strerror(errno));
        return -1;
    }
    if (memcmp(magic, "hsqs", 4) != 0) {
        rt_error("no squashfs payload in '%s': expected magic \"hsqs\" at offset %llu, found "
                 "%02x %02x %02x %02x",
                 path, (unsigned long long)offset, magic[0], magic[1], magic[2], magic[3]);
        return -1;
    }
    *offset_out = offset;
    return 0;
}

char *payload_read_section(const char *path, const char *section, size_t *size_out)
{
    int fd = open_readonly(path);
    if (fd < 0)
        return NULL;
    char *result = NULL, *names = NULL;
    struct elf_layout lay;
    struct elf_section strtab, sec;
    if (read_elf_layout(fd, path, &lay) != 0)
        goto out;
    if (lay.shstrndx >= lay.shnum) {
        rt_error("'%s' has no section name table (e_shstrndx %u)", path, lay.shstrndx);
        goto out;
    }
    if (read_section(fd, path, &lay, lay.shstrndx, &strtab) != 0)
        goto out;
    names = calloc(1, strtab.size + 1);
    if (names == NULL || read_exact(fd, names, strtab.size, strtab.offset) != 0) {
        rt_error("cannot read the section name table of '%s' at offset %llu: %s", path,
                 (unsigned long long)strtab.offset, names ? read_error_text() : "out of memory");
        goto out;
    }
    for (unsigned i = 0; i < lay.shnum; i++) {
        if (read_section(fd, path, &lay, i, &sec) != 0)
            goto out;
        if (sec.name >= strtab.size || strcmp(names + sec.name, section) != 0)
            continue;
        result = calloc(1, sec.size + 1);
        if (result == NULL || read_exact(fd, result, sec.size, sec.offset) != 0) {
            rt_error("cannot read section %s of '%s' (%llu bytes at offset %llu): %s", section,
                     path, (unsigned long long)sec.size, (unsigned long long)sec.offset,
                     result ? read_error_text() : "out of memory");
            free(result);
            result = NULL;
            goto out;
        }
        *size_out = sec.size;
        goto out;
    }
    rt_error("'%s' has no ELF section named %s", path, section);
out:
    free(names);
    close(fd);
    return result;
}

const char *payload_sqfs_strerror(sqfs_err err)
{
    switch (err) {
    case SQFS_OK: return "no error";
    case SQFS_BADFORMAT: return "not a squashfs image, or a damaged one";
    case SQFS_BADVERSION: return "unsupported squashfs version (need 4.0)";
    case SQFS_BADCOMP: return "compression method not built into this runtime";
    case SQFS_UNSUP: return "unsupported squashfs feature";
    case SQFS_ERR: break;
    }
    return "read or decompression error (truncated or corrupt image?)";
}

int payload_open_squashfs(sqfs *fs, const char *path, uint64_t offset)
{
    int fd = open_readonly(path);
    if (fd < 0)
        return -1;
    memset(fs, 0, sizeof *fs);
    sqfs_err err = sqfs_init(fs, fd, (size_t)offset);
    if (err != SQFS_OK) {
        rt_error("cannot open the squashfs image in '%s' at offset %llu: %s", path,
                 (unsigned long long)offset, payload_sqfs_strerror(err));
        close(fd); /* fs is left half-built; the caller only exits */
        return -1;
    }
    return 0;
}
