/* geoslew target image: main loop and mailbox dispatcher (see mailbox.h). */
#include "mailbox.h"

/* Not volatile: the harness only touches it while the core is halted inside
 * gs_target_wait, an external call the compiler must assume reads and writes globals. */
__attribute__((used)) gs_mailbox_t gs_mailbox;

static gs_natural_t g_natural;
static gs_spin_t g_spin;
static gs_coning_stepper_t g_stepper;
static gs_track_t g_track;
static gs_fsw_t g_fsw;
static gs_asym_t g_asym;
static gs_asym_planner_t g_asym_planner; /* in .bss, as flight code would hold it: not on the stack */
static gs_se2_planner_t g_se2;
static gs_planner_t g_planner;

int main(void);

void gs_target_dispatch(gs_mailbox_t *mb)
{
    gs_status_t st;
    gs_tgt_io_t *io = &mb->u;
    switch ((gs_tgt_cmd_t)mb->cmd) {
    case GS_TGT_NOP:
        st = GS_OK;
        break;
    case GS_TGT_NATURAL_INIT:
        st = gs_natural_init(&g_natural, &io->natural_init);
        break;
    case GS_TGT_NATURAL_EVAL:
        st = gs_natural_eval(&g_natural, io->sample.t, io->sample.q, io->sample.w);
        break;
    case GS_TGT_STEPPER_INIT:
        st = gs_coning_stepper_init(io->stepper_init.which == 0u ? &g_natural.motion : &g_spin.motion,
                                    io->stepper_init.t0, io->stepper_init.dt, &g_stepper);
        break;
    case GS_TGT_STEPPER_NEXT:
        st = gs_coning_stepper_next(&g_stepper, io->sample.q, io->sample.w);
        break;
    case GS_TGT_SPIN_INIT:
        st = gs_spin_init(&g_spin, &io->spin_init);
        break;
    case GS_TGT_SPIN_EVAL:
        st = gs_spin_eval(&g_spin, io->sample.t, io->sample.q, io->sample.w);
        break;
    case GS_TGT_PLAN_NATURAL:
        st = gs_plan_natural(&io->plan_natural.req, &io->plan_natural.out);
        break;
    case GS_TGT_PLAN_SPIN:
        st = gs_plan_spin(&io->plan_spin.req, &io->plan_spin.out);
        break;
    case GS_TGT_TRACK_INIT:
        st = gs_track_init(&g_track, &io->track_init);
        break;
    case GS_TGT_TRACK_STEP:
        st = gs_track_step(&g_track, io->track_step.q, io->track_step.w, io->track_step.q_d,
                           io->track_step.w_d, io->track_step.dt, io->track_step.coast_allowed,
                           &io->track_step.out);
        break;
    case GS_TGT_FSW_INIT:
        st = gs_fsw_init(&g_fsw, &io->fsw_init);
        break;
    case GS_TGT_FSW_RESET:
        st = gs_fsw_reset(&g_fsw);
        break;
    case GS_TGT_FSW_COMMAND:
        st = gs_fsw_command(&g_fsw, &io->fsw_command);
        break;
    case GS_TGT_FSW_STEP:
        st = gs_fsw_step(&g_fsw, &io->fsw_step.in, &io->fsw_step.out);
        break;
    case GS_TGT_ASYM_INIT:
        st = gs_asym_init(&g_asym, &io->asym_init);
        break;
    case GS_TGT_ASYM_EVAL:
        st = gs_asym_eval(&g_asym, io->sample.t, io->sample.q, io->sample.w);
        break;
    case GS_TGT_PLAN_ASYM:
        /* gs_plan_asym's sequence (begin + resume to the cap + result) on the image's instance */
        st = gs_asym_planner_begin(&g_asym_planner, &io->plan_asym.req);
        if (st == GS_OK) { st = gs_asym_planner_resume(&g_asym_planner, GS_PLAN_ASYM_WORK_MAX); }
        if (st == GS_PENDING) { st = gs_asym_planner_resume(&g_asym_planner, GS_PLAN_ASYM_STEP_UNITS_MAX); }
        if (st == GS_PENDING) { st = GS_ERR_WORK_CAP; }
        if (st == GS_OK) { st = gs_asym_planner_result(&g_asym_planner, &io->plan_asym.out); }
        break;
    case GS_TGT_SE2_PLAN:
        st = gs_se2_plan(&g_se2, &io->se2_plan.req, &io->se2_plan.out);
        break;
    case GS_TGT_PLANNER_BEGIN_NATURAL:
        st = gs_planner_begin_natural(&g_planner, &io->plan_natural.req);
        break;
    case GS_TGT_PLANNER_BEGIN_SPIN:
        st = gs_planner_begin_spin(&g_planner, &io->plan_spin.req);
        break;
    case GS_TGT_PLANNER_RESUME:
        io->planner_resume.drv_step = g_planner.drv.step;
        io->planner_resume.job_step = g_planner.job.step;
        st = gs_planner_resume(&g_planner, io->planner_resume.budget);
        (void)gs_planner_progress(&g_planner, &io->planner_resume.progress);
        break;
    case GS_TGT_PLANNER_RESULT_NATURAL:
        st = gs_planner_result_natural(&g_planner, &io->plan_natural.out);
        break;
    case GS_TGT_PLANNER_RESULT_SPIN:
        st = gs_planner_result_spin(&g_planner, &io->plan_spin.out);
        break;
    case GS_TGT_CMD_COUNT:
    default:
        mb->status = GS_TGT_BAD_COMMAND;
        return;
    }
    mb->status = (int32_t)st;
}

int main(void)
{
    gs_mailbox.magic = GS_TGT_MAGIC;
    for (;;) {
        gs_target_wait();
        gs_target_dispatch(&gs_mailbox);
        gs_mailbox.served = gs_mailbox.served + 1u;
    }
}
