/*
 * QEMU TCG plugin (plugin API v1, QEMU 7.2): guest instructions executed between marker addresses.
 *
 * Arguments, any number of regions:  r=NAME:START:END   (addresses as printed by nm; the Thumb bit is dropped)
 * Each time the guest executes the first instruction at START, a snapshot of the instruction counters is
 * taken; at END the difference since that snapshot is added to the region. At exit the plugin prints, per
 * region:  region NAME starts=N ends=N insns=N fp_arith=N fp_ldst_mov=N other=N
 * and one line  total insns=N  for the whole run. Single vCPU (the mps2 boards). No glib needed: only the
 * plugin header of the matching QEMU source (include/qemu/qemu-plugin.h).
 *
 * It grew from a single-region, glib-based plugin tried out when the firmware check was planned; this version
 * counts several regions and needs no glib.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <qemu-plugin.h>

QEMU_PLUGIN_EXPORT int qemu_plugin_version = QEMU_PLUGIN_VERSION;

enum { C_FPARITH, C_FPMEM, C_OTHER, NCLS };
static const char *cls_name[NCLS] = {"fp_arith", "fp_ldst_mov", "other"};
#define MAX_REGIONS 32

struct region {
    char name[64];
    uint64_t start, end;
    uint64_t starts, ends;
    uint64_t snap_total, snap_cls[NCLS];
    uint64_t insns, cls[NCLS];
};
static struct region regions[MAX_REGIONS];
static int n_regions;
static uint64_t total, cls[NCLS];

static void on_start(unsigned int cpu, void *udata) {
    struct region *r = udata;
    r->starts++;
    r->snap_total = total;
    for (int i = 0; i < NCLS; i++) r->snap_cls[i] = cls[i];
}

static void on_end(unsigned int cpu, void *udata) {
    struct region *r = udata;
    if (r->starts == r->ends) return; /* an end without a start: ignore */
    r->ends++;
    r->insns += total - r->snap_total;
    for (int i = 0; i < NCLS; i++) r->cls[i] += cls[i] - r->snap_cls[i];
}

static int has_prefix(const char *s, const char *p) { return strncmp(s, p, strlen(p)) == 0; }

static int classify(const char *d) {
    static const char *arith[] = {"vadd", "vsub", "vmul", "vmla", "vmls", "vnmul", "vnmla", "vnmls", "vfma",
                                  "vfms", "vfnm", "vdiv", "vsqrt", "vneg", "vabs", "vcmp", "vcvt", "vmaxnm",
                                  "vminnm", "vrint", "vsel", NULL};
    static const char *mem[] = {"vldr", "vstr", "vldm", "vstm", "vpush", "vpop", "vmov", "vmrs", "vmsr", NULL};
    for (int i = 0; arith[i]; i++) if (has_prefix(d, arith[i])) return C_FPARITH;
    for (int i = 0; mem[i]; i++) if (has_prefix(d, mem[i])) return C_FPMEM;
    return C_OTHER;
}

static void tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb) {
    size_t n = qemu_plugin_tb_n_insns(tb);
    for (size_t i = 0; i < n; i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        uint64_t va = qemu_plugin_insn_vaddr(insn);
        for (int r = 0; r < n_regions; r++) {
            /* End first: a region whose end is another's start still closes before the next opens. */
            if (va == regions[r].end)
                qemu_plugin_register_vcpu_insn_exec_cb(insn, on_end, QEMU_PLUGIN_CB_NO_REGS, &regions[r]);
        }
        for (int r = 0; r < n_regions; r++) {
            if (va == regions[r].start)
                qemu_plugin_register_vcpu_insn_exec_cb(insn, on_start, QEMU_PLUGIN_CB_NO_REGS, &regions[r]);
        }
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &total, 1);
        char *d = qemu_plugin_insn_disas(insn);
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &cls[classify(d ? d : "")], 1);
        free(d);
    }
}

static void at_exit(qemu_plugin_id_t id, void *p) {
    char line[256];
    for (int r = 0; r < n_regions; r++) {
        struct region *g = &regions[r];
        snprintf(line, sizeof line,
                 "region %s starts=%" PRIu64 " ends=%" PRIu64 " insns=%" PRIu64 " %s=%" PRIu64 " %s=%" PRIu64
                 " %s=%" PRIu64 "\n",
                 g->name, g->starts, g->ends, g->insns, cls_name[0], g->cls[0], cls_name[1], g->cls[1],
                 cls_name[2], g->cls[2]);
        qemu_plugin_outs(line);
    }
    snprintf(line, sizeof line, "total insns=%" PRIu64 "\n", total);
    qemu_plugin_outs(line);
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv) {
    for (int i = 0; i < argc; i++) {
        if (!has_prefix(argv[i], "r=")) {
            fprintf(stderr, "region plugin: unknown argument '%s' (expected r=NAME:START:END)\n", argv[i]);
            return -1;
        }
        if (n_regions == MAX_REGIONS) {
            fprintf(stderr, "region plugin: more than %d regions\n", MAX_REGIONS);
            return -1;
        }
        struct region *g = &regions[n_regions];
        const char *spec = argv[i] + 2, *c1 = strchr(spec, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
        if (!c1 || !c2 || c1 == spec || (size_t)(c1 - spec) >= sizeof g->name) {
            fprintf(stderr, "region plugin: bad region '%s' (expected r=NAME:START:END)\n", argv[i]);
            return -1;
        }
        memcpy(g->name, spec, (size_t)(c1 - spec));
        char *tail;
        g->start = strtoull(c1 + 1, &tail, 0) & ~1ULL;
        if (tail != c2) { fprintf(stderr, "region plugin: bad START in '%s'\n", argv[i]); return -1; }
        g->end = strtoull(c2 + 1, &tail, 0) & ~1ULL;
        if (*tail != '\0') { fprintf(stderr, "region plugin: bad END in '%s'\n", argv[i]); return -1; }
        n_regions++;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, tb_trans);
    qemu_plugin_register_atexit_cb(id, at_exit, NULL);
    return 0;
}
