/**
 * @file mailbox.h
 * @brief The target image's command mailbox: one struct in RAM at the symbol gs_mailbox.
 *
 * The harness (pyharness/pil.py) writes `cmd` and the command's input member of `u`,
 * resumes the core at gs_target_wait, and reads `status` and the output member when the
 * core stops at gs_target_wait again. Layouts (and the command numbers) are read from the
 * image's DWARF, so nothing here is mirrored by hand on the host side: arm-none-eabi
 * enums are short (-fshort-enums is the AAPCS default), so host and target layouts of
 * the library's structs differ.
 *
 * Instance state (the references, the stepper, the tracking law, the flight module) lives in the image's .bss; the
 * *_INIT commands set it up and the sample commands use it, as flight code would.
 */
#ifndef GEOSLEW_TARGET_MAILBOX_H
#define GEOSLEW_TARGET_MAILBOX_H

#include "geoslew/natural.h"
#include "geoslew/spin.h"
#include "geoslew/plan.h"
#include "geoslew/track.h"
#include "geoslew/fsw.h"

#define GS_TGT_MAGIC 0x47534C57u /* "GSLW": written by main once startup has run */

typedef enum {
    GS_TGT_NOP = 0,             /**< nothing: measures the dispatch overhead */
    GS_TGT_NATURAL_INIT = 1,    /**< in natural_init -> gs_natural_init into the image's instance */
    GS_TGT_NATURAL_EVAL = 2,    /**< in sample.t, out sample.q/w: gs_natural_eval (direct) */
    GS_TGT_STEPPER_INIT = 3,    /**< in stepper_init: a stepper on the natural (0) or spin (1) motion */
    GS_TGT_STEPPER_NEXT = 4,    /**< out sample.q/w: gs_coning_stepper_next (recurrence) */
    GS_TGT_SPIN_INIT = 5,       /**< in spin_init -> gs_spin_init */
    GS_TGT_SPIN_EVAL = 6,       /**< in sample.t, out sample.q/w: gs_spin_eval (direct) */
    GS_TGT_PLAN_NATURAL = 7,    /**< plan_natural.req -> plan_natural.out */
    GS_TGT_PLAN_SPIN = 8,       /**< plan_spin.req -> plan_spin.out */
    GS_TGT_TRACK_INIT = 9,      /**< in track_init -> gs_track_init into the image's instance */
    GS_TGT_TRACK_STEP = 10,     /**< track_step inputs -> track_step.out: gs_track_step (PD + limits) */
    GS_TGT_FSW_INIT = 11,       /**< in fsw_init -> gs_fsw_init into the image's flight module */
    GS_TGT_FSW_RESET = 12,      /**< gs_fsw_reset */
    GS_TGT_FSW_COMMAND = 13,    /**< in fsw_command -> gs_fsw_command */
    GS_TGT_FSW_STEP = 14,       /**< fsw_step.in -> fsw_step.out: gs_fsw_step (one control cycle) */
    GS_TGT_PLANNER_BEGIN_NATURAL = 15, /**< plan_natural.req -> gs_planner_begin_natural into the image's planner */
    GS_TGT_PLANNER_BEGIN_SPIN = 16,    /**< plan_spin.req -> gs_planner_begin_spin */
    GS_TGT_PLANNER_RESUME = 17,        /**< planner_resume.budget -> gs_planner_resume, then .progress */
    GS_TGT_PLANNER_RESULT_NATURAL = 18,/**< -> plan_natural.out (gs_planner_result_natural) */
    GS_TGT_PLANNER_RESULT_SPIN = 19,   /**< -> plan_spin.out (gs_planner_result_spin) */
    GS_TGT_CMD_COUNT = 20
} gs_tgt_cmd_t;

#define GS_TGT_BAD_COMMAND (-100) /**< status for an unknown command id */

typedef struct {
    gs_real_t t;               /**< in: sample time [s] (direct evaluation commands) */
    gs_real_t q[4];            /**< out: attitude */
    gs_real_t w[3];            /**< out: body rate [rad/s] */
} gs_tgt_sample_t;

typedef struct {
    uint32_t which;            /**< 0: the natural instance's motion, 1: the spin instance's */
    gs_real_t t0, dt;          /**< grid [s] */
} gs_tgt_stepper_init_t;

typedef struct {
    gs_plan_natural_req_t req;
    gs_plan_natural_out_t out;
} gs_tgt_plan_natural_t;

typedef struct {
    gs_plan_spin_req_t req;
    gs_plan_spin_out_t out;
} gs_tgt_plan_spin_t;

typedef struct {
    gs_real_t q[4], w[3];      /**< measured attitude and body rate [rad/s] */
    gs_real_t q_d[4], w_d[3];  /**< reference attitude and rate [rad/s] */
    gs_real_t dt;              /**< control period [s] */
    int32_t coast_allowed;
    gs_track_out_t out;
} gs_tgt_track_step_t;

typedef struct {
    gs_fsw_in_t in;
    gs_fsw_out_t out;
} gs_tgt_fsw_step_t;

typedef struct {
    uint32_t budget;              /**< in: work units for this call */
    gs_plan_progress_t progress;  /**< out: progress after the call */
    int32_t drv_step, job_step;   /**< out: the planner's private driver and job steps before the call
                                       (diagnostics for the per-action instruction profile) */
} gs_tgt_planner_resume_t;

typedef union {
    gs_natural_cfg_t natural_init;
    gs_spin_cfg_t spin_init;
    gs_tgt_sample_t sample;
    gs_tgt_stepper_init_t stepper_init;
    gs_tgt_plan_natural_t plan_natural;
    gs_tgt_plan_spin_t plan_spin;
    gs_track_cfg_t track_init;
    gs_tgt_track_step_t track_step;
    gs_fsw_cfg_t fsw_init;
    gs_fsw_cmd_t fsw_command;
    gs_tgt_fsw_step_t fsw_step;
    gs_tgt_planner_resume_t planner_resume;
} gs_tgt_io_t;

typedef struct {
    uint32_t magic;            /**< GS_TGT_MAGIC once main runs */
    uint32_t cmd;              /**< gs_tgt_cmd_t, written by the harness */
    int32_t status;            /**< gs_status_t of the last command (or GS_TGT_BAD_COMMAND) */
    uint32_t served;           /**< commands served since reset */
    gs_tgt_io_t u;
} gs_mailbox_t;

extern gs_mailbox_t gs_mailbox;

/** Run the command in gs_mailbox and store its status. */
void gs_target_dispatch(gs_mailbox_t *mb);

/** Stop point for the harness (startup.S): bkpt, then return. */
void gs_target_wait(void);

#endif /* GEOSLEW_TARGET_MAILBOX_H */
