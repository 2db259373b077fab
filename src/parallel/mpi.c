/*
 * mpi.c - the distribution layer on MPI (Open MPI from Debian).
 *
 * Processes.  The parent is the program the user started, or rank 0 under
 * mpirun; its slaves are the processes vlParallel spawns (MPI_Comm_spawn
 * with the host in the info) or the other ranks.  MPI is initialised only
 * in processes started by MPI (vlInit) or when vlParallel first spawns, so
 * a program that never asks for it pays nothing.  Each slave is a link:
 * a communicator and the slave's rank in it.
 *
 * Handshake.  The parent sends each new slave INIT {nice}; the slave sets
 * its niceness and answers HELLO {pid, host}, which lets the parent watch
 * a slave on its own host by its pid.
 *
 * A job (vlt_share), numbered by `seq`, the same count in every process:
 *
 *   slave                                   parent
 *   REQ {seq, 2, sig}  ------------------>  ASSIGN {seq, u, first, count} x2
 *                                             (or DONE {seq})
 *   compute; RESULT {seq, u, ok} bytes -->  store; ASSIGN one more or DONE
 *   ... until DONE and its queue is empty    computes units itself between
 *                                            serving messages
 *
 * A unit is a run of the job's items (the parent picks the length, about
 * eight units a process); units are taken from one list (units given back by failed slaves first,
 * then in order), so every unit is computed once; each process computes a
 * unit the same way, so the output does not depend on who did it.  A
 * slave that dies (its pid is gone, or it sends nothing for
 * VL_PARALLEL_TIMEOUT seconds, default 60, while it holds units) is
 * dropped and its units are computed by the parent: the job then reports
 * ERR_PVM, its output complete.  A REQ of an earlier job (a slave started
 * late, catching up) is answered DONE at once; a REQ of the next job (a
 * slave told DONE while the parent finishes its own last unit) waits for
 * that job, which the parent then starts by answering it.  sig (items and
 * item size) must match the parent's job too: should a process ever skip
 * a job, the others' units go to nobody but their own job (DONE).
 *
 * At the final vlEnd the parent answers every REQ with DONE until each
 * slave says BYE, then every process finalises MPI.  Open MPI picks its
 * network interfaces itself; where only some reach the other hosts (or,
 * for a single host, only loopback should be used) set
 * OMPI_MCA_btl_tcp_if_include and OMPI_MCA_oob_tcp_if_include (README).  All MPI calls are made by
 * the thread that calls vlInit / vlEnd (the render workers never call MPI).
 */
#ifdef VLIB_HAVE_MPI
#include <mpi.h>
#include <netdb.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "parallel/parallel.h"
#include "util/util.h"

enum { T_INIT = 11, T_HELLO, T_REQ, T_ASSIGN, T_DONE, T_RESULT, T_BYE };

#define VLT_PREFETCH 2                  /* units a slave holds at once */
#define VLT_HOST 64

typedef struct slave_t {
    MPI_Comm comm;
    int rank;
    int alive;
    int pid;
    int local;                          /* on this host: watched by its pid */
    int told;                           /* told DONE in this job */
    int early, early_seq, early_sig;    /* units it asked for in a job ahead */
    int held[VLT_PREFETCH];             /* units it holds in this job */
    int n_held;
    double last;                        /* time of its latest message */
} slave_t;

static struct {
    int mpi;                            /* MPI initialised here */
    int slave;
    MPI_Comm up;                        /* slave: to the parent (rank 0) */
    slave_t *links;
    int n_links, cap_links;
    int seq;                            /* jobs so far */
    unsigned char *buf;                 /* message scratch */
    size_t cap_buf;
} g;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void nap(void)
{
    struct timespec ts = {0, 200000};   /* 0.2 ms: polling, no busy loop */
    nanosleep(&ts, NULL);
}

static double timeout(void)
{
    const char *e = getenv("VL_PARALLEL_TIMEOUT");
    double t = e ? atof(e) : 0;
    return t > 0 ? t : 60;
}

static int start_mpi(void)
{
    if (g.mpi)
        return 1;
    int inited = 0, provided;
    /* a slave that ends badly must not take the program down with it
     * (Open MPI aborts every job of the run when one process exits with a
     * non-zero status): its units are done here instead (vlt_share); the
     * runtime Open MPI starts for spawning inherits this */
    setenv("OMPI_MCA_orte_abort_non_zero_exit", "0", 0);
    MPI_Initialized(&inited);
    if (!inited && MPI_Init_thread(NULL, NULL, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
        return 0;
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_set_errhandler(MPI_COMM_SELF, MPI_ERRORS_RETURN);
    g.mpi = 1;
    return 1;
}

static int grow_buf(size_t n)
{
    if (n <= g.cap_buf)
        return 1;
    unsigned char *b = vl_realloc(g.buf, n);
    if (!b)
        return 0;
    g.buf = b;
    g.cap_buf = n;
    return 1;
}

/* Wait up to `secs` for a message with `tag` from (rank, comm). */
static int recv_timed(void *data, int count, MPI_Datatype t, int rank, int tag, MPI_Comm comm, double secs)
{
    MPI_Request rq;
    if (MPI_Irecv(data, count, t, rank, tag, comm, &rq) != MPI_SUCCESS)
        return 0;
    double end = now() + secs;
    for (;;) {
        int flag = 0;
        if (MPI_Test(&rq, &flag, MPI_STATUS_IGNORE) != MPI_SUCCESS)
            return 0;
        if (flag)
            return 1;
        if (now() > end) {
            MPI_Cancel(&rq);
            MPI_Request_free(&rq);
            return 0;
        }
        nap();
    }
}

/* Whether a slave on this host has ended: gone, or a zombie its launcher
 * has not reaped yet (kill(pid, 0) still succeeds for those). */
static int ended(int pid)
{
    char path[64], buf[256];
    snprintf(path, sizeof path, "/proc/%d/stat", pid);
    FILE *f = fopen(path, "r");
    if (!f)
        return kill(pid, 0) != 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    const char *close = strrchr(buf, ')');   /* "pid (comm) state ..." */
    return close && close[1] == ' ' && (close[2] == 'Z' || close[2] == 'X');
}

/* Send a control message (4 ints) to slave l: NULL, or why it cannot
 * take it.  The parent never blocks on a slave: a send to one that has
 * died can wait for ever in Open MPI's TCP layer, so the send is posted
 * and polled, giving up once the slave has ended or the time limit passes. */
static const char *tell(slave_t *l, const int msg[4], int tag)
{
    MPI_Request rq;
    if (l->local && ended(l->pid))
        return "has died";
    if (MPI_Isend(msg, 4, MPI_INT, l->rank, tag, l->comm, &rq) != MPI_SUCCESS)
        return "cannot be sent to";
    double end = now() + timeout();
    for (;;) {
        int flag = 0;
        if (MPI_Test(&rq, &flag, MPI_STATUS_IGNORE) != MPI_SUCCESS)
            return "cannot be sent to";
        if (flag)
            return NULL;
        if (now() > end || (l->local && ended(l->pid))) {
            MPI_Request_free(&rq);
            return "did not take a message";
        }
        nap();
    }
}

/* Parent side of the handshake with slave `rank` of comm. */
static int greet(MPI_Comm comm, int rank, int nice_value, char why[VLI_WHY])
{
    char host[VLT_HOST] = "", me[VLT_HOST] = "";
    int hello[1 + VLT_HOST / sizeof(int)];
    slave_t *l;
    if (MPI_Send(&nice_value, 1, MPI_INT, rank, T_INIT, comm) != MPI_SUCCESS ||
        !recv_timed(hello, (int)(sizeof hello / sizeof(int)), MPI_INT, rank, T_HELLO, comm, 30)) {
        snprintf(why, VLI_WHY, "slave %d did not answer", rank);
        return 0;
    }
    if (!(l = VL_PUSH(g.links, g.n_links, g.cap_links))) {
        snprintf(why, VLI_WHY, "no memory for the slaves");
        return 0;
    }
    memcpy(host, hello + 1, VLT_HOST - 1);
    gethostname(me, sizeof me - 1);
    *l = (slave_t){.comm = comm, .rank = rank, .alive = 1, .pid = hello[0], .local = !strcmp(host, me)};
    return 1;
}

/* Slave side: niceness from the parent, then who we are. */
static void answer_greeting(void)
{
    int nice_value = 0, hello[1 + VLT_HOST / sizeof(int)] = {0};
    MPI_Recv(&nice_value, 1, MPI_INT, 0, T_INIT, g.up, MPI_STATUS_IGNORE);
    /* API.md vlParallel: nice applied in the slave before it renders */
    if (nice_value > 0)
        setpriority(PRIO_PROCESS, 0, nice_value > 19 ? 19 : nice_value);
    hello[0] = (int)getpid();
    gethostname((char *)(hello + 1), VLT_HOST - 1);
    MPI_Send(hello, (int)(sizeof hello / sizeof(int)), MPI_INT, 0, T_HELLO, g.up);
}

void vlt_init(void)
{
    /* only processes that MPI started take part at vlInit */
    if (g.mpi || (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMIX_RANK")))
        return;
    if (!start_mpi())
        return;
    MPI_Comm parent;
    MPI_Comm_get_parent(&parent);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (parent != MPI_COMM_NULL) {
        g.slave = 1;
        g.up = parent;
        MPI_Comm_set_errhandler(parent, MPI_ERRORS_RETURN);
        answer_greeting();
    } else if (rank > 0) {
        g.slave = 1;
        g.up = MPI_COMM_WORLD;
        answer_greeting();
    } else {
        char why[VLI_WHY];
        for (int r = 1; r < size; r++)
            greet(MPI_COMM_WORLD, r, 0, why);
    }
}

int vlt_is_parent(void) { return !g.slave; }

int vlt_processes(void)
{
    int n = 1;
    for (int i = 0; i < g.n_links; i++)
        n += g.links[i].alive;
    return g.slave ? 2 : n;
}

/* ---- vlParallel ---------------------------------------------------------- */

vlenum vlt_spawn(const char *machine, const char *file, int argc, char **argv, int nice_value,
                 int tasks, char why[VLI_WHY])
{
    struct stat st;
    struct addrinfo *ai = NULL;
    /* Open MPI waits for ever for a program that does not exist, or a host
     * it cannot reach: look first */
    if (stat(file, &st) != 0 || !S_ISREG(st.st_mode) || access(file, X_OK) != 0) {
        snprintf(why, VLI_WHY, "%s is not an executable file", file);
        return ERR_PVM;
    }
    if (getaddrinfo(machine, NULL, NULL, &ai) != 0) {
        snprintf(why, VLI_WHY, "unknown host %s", machine);
        return ERR_PVM;
    }
    freeaddrinfo(ai);
    /* slaves on this host talk over loopback unless told otherwise: other
     * interfaces may lead nowhere (and Open MPI then waits for ever); a
     * program that spawns on other hosts names its interfaces (README) */
    char me[VLT_HOST] = "";
    gethostname(me, sizeof me - 1);
    if (!g.mpi && (!strcmp(machine, "localhost") || !strcmp(machine, me))) {
        setenv("OMPI_MCA_btl_tcp_if_include", "lo", 0);
        setenv("OMPI_MCA_oob_tcp_if_include", "lo", 0);
    }
    if (!start_mpi()) {
        snprintf(why, VLI_WHY, "MPI did not start");
        return ERR_PVM;
    }
    char **args = vl_calloc((size_t)argc + 1, sizeof *args);
    int *errs = args ? vl_calloc((size_t)tasks, sizeof *errs) : NULL;
    if (!errs) {
        vl_free(args);
        snprintf(why, VLI_WHY, "no memory to start slaves");
        return ERR_PVM;
    }
    for (int i = 0; i < argc; i++)
        args[i] = argv[i];
    char cwd[4096];
    MPI_Info info;
    MPI_Info_create(&info);
    MPI_Info_set(info, "host", (char *)machine);
    /* slaves may outnumber the host's cores (Open MPI's slots): they share them */
    MPI_Info_set(info, "map_by", ":OVERSUBSCRIBE");
    if (getcwd(cwd, sizeof cwd))
        MPI_Info_set(info, "wdir", cwd);
    MPI_Comm ic;
    int rc = MPI_Comm_spawn((char *)file, argc ? args : MPI_ARGV_NULL, tasks, info, 0, MPI_COMM_SELF, &ic, errs);
    MPI_Info_free(&info);
    int started = rc == MPI_SUCCESS;
    for (int i = 0; i < tasks && started; i++)
        started = errs[i] == MPI_SUCCESS;
    vl_free(errs);
    vl_free(args);
    if (!started) {
        snprintf(why, VLI_WHY, "MPI_Comm_spawn failed");
        return ERR_PVM;
    }
    MPI_Comm_set_errhandler(ic, MPI_ERRORS_RETURN);
    int ok = 1;
    for (int r = 0; r < tasks; r++)
        ok &= greet(ic, r, nice_value, why);
    return ok ? ERR_OK : ERR_PVM;
}

/* ---- jobs: the slave's side ------------------------------------------------ */

/* A job's signature: its items and their size, as every process has them. */
static int signature(const vlt_work *w)
{
    return (int)(((unsigned)w->n * 2654435761u ^ (unsigned)w->size) & 0x7fffffffu);
}

static vlenum work_for_parent(const vlt_work *w, int seq, char why[VLI_WHY])
{
    int req[3] = {seq, VLT_PREFETCH, signature(w)}, queue[VLT_PREFETCH + 1][3], n_queue = 0, done = 0;
    vlenum err = ERR_OK;
    MPI_Send(req, 3, MPI_INT, 0, T_REQ, g.up);
    for (;;) {
        /* take what the parent has said: wait only with nothing to do */
        while (!done) {
            MPI_Status st;
            int flag = 1, msg[4];
            if (n_queue)
                MPI_Iprobe(0, MPI_ANY_TAG, g.up, &flag, &st);
            else if (MPI_Probe(0, MPI_ANY_TAG, g.up, &st) != MPI_SUCCESS)
                return ERR_PVM;
            if (!flag)
                break;
            MPI_Recv(msg, 4, MPI_INT, 0, st.MPI_TAG, g.up, MPI_STATUS_IGNORE);
            if (msg[0] != seq)
                continue;           /* a DONE for a job already left */
            if (st.MPI_TAG == T_DONE)
                done = 1;
            else if (st.MPI_TAG == T_ASSIGN && n_queue < VLT_PREFETCH + 1)
                memcpy(queue[n_queue++], msg + 1, sizeof queue[0]);
        }
        if (!n_queue) {
            if (done)
                return err;
            continue;
        }
        int u = queue[0][0], first = queue[0][1], count = queue[0][2];
        n_queue--;
        memmove(queue, queue + 1, sizeof queue[0] * (size_t)n_queue);
        size_t len = (size_t)count * w->size;
        vlenum e = w->run(w->ctx, first, count, why);
        if (e != ERR_OK)
            err = e;
        int head[3] = {seq, u, e == ERR_OK};
        if (!grow_buf(sizeof head + len)) {
            head[2] = 0;
            len = 0;
            grow_buf(sizeof head);
        }
        memcpy(g.buf, head, sizeof head);
        if (head[2])
            memcpy(g.buf + sizeof head, w->out + w->base + (size_t)first * w->size, len);
        MPI_Send(g.buf, (int)(sizeof head + (head[2] ? len : 0)), MPI_BYTE, 0, T_RESULT, g.up);
    }
}

/* ---- jobs: the parent's side ------------------------------------------------ */

typedef struct share {
    const vlt_work *w;
    int seq;
    int per, n;                         /* items a unit, units */
    int next;                           /* units not yet handed out start here */
    int *redo;                          /* units given back */
    int n_redo;
    char *finished;                     /* per unit */
    int n_finished;
    int failed;                         /* a slave was lost */
} share;

static int take(share *s)
{
    while (s->n_redo)
        if (!s->finished[s->redo[--s->n_redo]])
            return s->redo[s->n_redo];
    return s->next < s->n ? s->next++ : -1;
}

/* The items of unit u. */
static void unit_items(const share *s, int u, int *first, int *count)
{
    *first = u * s->per;
    *count = *first + s->per <= s->w->n ? s->per : s->w->n - *first;
}

static void drop(share *s, slave_t *l, const char *why)
{
    l->alive = 0;
    s->failed = 1;
    for (int i = 0; i < l->n_held; i++)
        s->redo[s->n_redo++] = l->held[i];
    l->n_held = 0;
    if (getenv("VL_DEBUG"))
        fprintf(stderr, "vlib: ERR_PVM: slave %d (pid %d) %s; its work is done here\n", l->rank, l->pid, why);
}

/* Tell l that job seq has no more units for it; a slave that does not
 * take it is dropped (in a job, s: its units are done here) or, with s
 * NULL (the final vlEnd), just no longer waited for. */
static void say_done(share *s, slave_t *l, int seq)
{
    int msg[4] = {seq, -1, 0, 0};
    const char *why = tell(l, msg, T_DONE);
    if (why && s)
        drop(s, l, why);
    else if (why)
        l->alive = 0;
}

static void give(share *s, slave_t *l, int count)
{
    for (int i = 0; i < count && l->alive && !l->told; i++) {
        int u = l->n_held < VLT_PREFETCH ? take(s) : -1;
        int msg[4] = {s->seq, u, 0, 0};
        if (u >= 0) {
            unit_items(s, u, &msg[2], &msg[3]);
            l->held[l->n_held++] = u;   /* given back by drop if the send fails */
        }
        const char *why = tell(l, msg, u < 0 ? T_DONE : T_ASSIGN);
        if (why)
            drop(s, l, why);
        else if (u < 0)
            l->told = 1;
    }
}

/* A REQ that l sent for a job ahead of the parent's, once the parent is
 * in that job (units) or past it (DONE: a job of one item is not shared).
 * With s NULL (the final vlEnd) every such REQ is answered DONE. */
static void answer_early(share *s, slave_t *l)
{
    if (!l->alive || !l->early_seq || (s && l->early_seq > s->seq))
        return;
    if (s && l->early_seq == s->seq && l->early_sig == signature(s->w)) {
        give(s, l, l->early);
    } else {
        say_done(s, l, l->early_seq);
    }
    l->early_seq = 0;
}

/* One message from l, if there is one. */
static int serve(share *s, slave_t *l)
{
    MPI_Status st;
    int flag = 0, count = 0;
    if (MPI_Iprobe(l->rank, MPI_ANY_TAG, l->comm, &flag, &st) != MPI_SUCCESS) {
        drop(s, l, "cannot be reached");
        return 0;
    }
    if (!flag)
        return 0;
    l->last = now();
    MPI_Get_count(&st, MPI_BYTE, &count);
    if (!grow_buf((size_t)count + 16)) {
        drop(s, l, "sent more than memory holds");
        return 0;
    }
    MPI_Recv(g.buf, count, MPI_BYTE, l->rank, st.MPI_TAG, l->comm, MPI_STATUS_IGNORE);
    int head[3] = {0, 0, 0};
    memcpy(head, g.buf, count < (int)sizeof head ? (size_t)count : sizeof head);
    if (st.MPI_TAG == T_REQ) {
        if (head[0] > s->seq) {
            l->early = head[1];
            l->early_seq = head[0];
            l->early_sig = head[2];
        } else if (head[0] != s->seq || head[2] != signature(s->w)) {
            say_done(s, l, head[0]);   /* catching up (that job is over), or not this job */
        } else {
            give(s, l, head[1]);
        }
    } else if (st.MPI_TAG == T_BYE) {
        /* it left its last job early (told DONE while the parent finished
         * its own units) and has reached the final vlEnd: nothing more
         * will come from it, and vlt_finish must not wait for this BYE */
        l->alive = 0;
    } else if (st.MPI_TAG == T_RESULT && head[0] == s->seq) {
        int u = head[1], held = 0;
        for (int i = 0; i < l->n_held; i++)
            if (l->held[i] == u) {
                l->held[i] = l->held[--l->n_held];
                held = 1;
                break;
            }
        int first, n;
        unit_items(s, u, &first, &n);
        size_t len = (size_t)n * s->w->size;
        if (held && head[2] && (size_t)count == sizeof head + len && !s->finished[u]) {
            memcpy(s->w->out + s->w->base + (size_t)first * s->w->size, g.buf + sizeof head, len);
            s->finished[u] = 1;
            s->n_finished++;
        } else if (held && !s->finished[u]) {
            s->redo[s->n_redo++] = u;    /* it could not: done here */
        }
        give(s, l, 1);
    }
    return 1;
}

static void watch(share *s, slave_t *l, double limit)
{
    if (!l->alive || !l->n_held)
        return;
    if (l->local && ended(l->pid))
        drop(s, l, "has died");
    else if (now() - l->last > limit)
        drop(s, l, "stopped answering");
}

vlenum vlt_share(const vlt_work *w, char why[VLI_WHY])
{
    int seq = ++g.seq;
    if (g.slave)
        return work_for_parent(w, seq, why);
    if (vlt_processes() == 1 || w->n < 2)
        return w->n > 0 ? w->run(w->ctx, 0, w->n, why) : ERR_OK;
    share s = {.w = w, .seq = seq};
    s.per = (w->n + 8 * vlt_processes() - 1) / (8 * vlt_processes());
    s.n = (w->n + s.per - 1) / s.per;
    s.redo = vl_calloc((size_t)s.n + 1, sizeof *s.redo);
    s.finished = vl_calloc((size_t)s.n + 1, 1);
    if (!s.redo || !s.finished) {
        vl_free(s.redo);
        vl_free(s.finished);
        snprintf(why, VLI_WHY, "no memory to share the work");
        return ERR_INSUFFICIENTMEMORY;
    }
    double limit = timeout();
    for (int i = 0; i < g.n_links; i++) {
        g.links[i].told = !g.links[i].alive;
        g.links[i].n_held = 0;
        g.links[i].last = now();
    }
    for (int i = 0; i < g.n_links; i++)
        answer_early(&s, &g.links[i]);
    vlenum err = ERR_OK;
    while (s.n_finished < s.n && err == ERR_OK) {
        int busy = 0;
        for (int i = 0; i < g.n_links; i++) {
            if (g.links[i].alive)
                while (serve(&s, &g.links[i]))
                    busy = 1;
            watch(&s, &g.links[i], limit);
        }
        int u = take(&s);
        if (u >= 0) {
            int first, count;
            unit_items(&s, u, &first, &count);
            err = w->run(w->ctx, first, count, why);
            s.finished[u] = 1;
            s.n_finished++;
        } else if (!busy) {
            nap();
        }
    }
    /* every slave leaves the job: those still waiting are told so */
    for (int i = 0; i < g.n_links; i++)
        if (g.links[i].alive && !g.links[i].told)
            say_done(&s, &g.links[i], seq);
    vl_free(s.redo);
    vl_free(s.finished);
    if (err == ERR_OK && s.failed) {
        snprintf(why, VLI_WHY, "a slave was lost; the parent did its work");
        return ERR_PVM;
    }
    return err;
}

/* ---- the end ---------------------------------------------------------------- */

void vlt_finish(void)
{
    if (!g.mpi)
        return;
    if (g.slave) {
        int bye[2] = {g.seq, 0};
        MPI_Send(bye, 2, MPI_INT, 0, T_BYE, g.up);
    } else {
        /* answer late slaves until each has said goodbye */
        for (int i = 0; i < g.n_links; i++)
            answer_early(NULL, &g.links[i]);
        double end = now() + timeout();
        int waiting = 1;
        while (waiting && now() < end) {
            waiting = 0;
            for (int i = 0; i < g.n_links; i++) {
                slave_t *l = &g.links[i];
                MPI_Status st;
                int flag = 0, msg[3];
                if (!l->alive)
                    continue;
                if (l->local && ended(l->pid)) {
                    l->alive = 0;
                    continue;
                }
                waiting = 1;
                if (MPI_Iprobe(l->rank, MPI_ANY_TAG, l->comm, &flag, &st) != MPI_SUCCESS || !flag)
                    continue;
                int count = 0;
                MPI_Get_count(&st, MPI_BYTE, &count);
                if (!grow_buf((size_t)count + 16))
                    break;
                MPI_Recv(g.buf, count, MPI_BYTE, l->rank, st.MPI_TAG, l->comm, MPI_STATUS_IGNORE);
                memcpy(msg, g.buf, sizeof msg);
                if (st.MPI_TAG == T_BYE) {
                    l->alive = 0;
                } else if (st.MPI_TAG == T_REQ) {
                    say_done(NULL, l, msg[0]);
                }
            }
            if (waiting)
                nap();
        }
        for (int i = 0; i < g.n_links && getenv("VL_DEBUG"); i++)
            if (g.links[i].alive)
                fprintf(stderr, "vlib: slave %d (pid %d) did not say goodbye within %g s\n",
                        g.links[i].rank, g.links[i].pid, timeout());
    }
    vl_free(g.links);
    vl_free(g.buf);
    MPI_Finalize();
    memset(&g, 0, sizeof g);
}
#endif
