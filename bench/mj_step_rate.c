/* Bare mj_step on one model, for comparing MuJoCo builds (scripts/mujoco_versions.sh compiles it
 * against the system's MuJoCo and against the Python package's): steps per second of
 * mj_step with uniformly random controls, restarted at qpos0 every `episode` steps, best of 3.
 *   mj_step_rate MODEL.xml STEPS EPISODE */
#include <mujoco/mujoco.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s MODEL.xml STEPS EPISODE\n", argv[0]);
    return 2;
  }
  char error[1000];
  mjModel* m = mj_loadXML(argv[1], NULL, error, sizeof error);
  if (!m) {
    fprintf(stderr, "%s: %s\n", argv[1], error);
    return 1;
  }
  mjData* d = mj_makeData(m);
  const long steps = atol(argv[2]), episode = atol(argv[3]);
  unsigned state = 1;
  double best = 1e300;
  for (int round = 0; round < 3; ++round) {
    mj_resetData(m, d);
    const double t0 = now();
    for (long i = 0; i < steps; ++i) {
      for (int j = 0; j < m->nu; ++j) {
        state = state * 1103515245u + 12345u;
        const double lo = m->actuator_ctrlrange[2 * j], hi = m->actuator_ctrlrange[2 * j + 1];
        const double u = (double)((state >> 8) & 0xffff) / 65536.0;
        d->ctrl[j] = m->actuator_ctrllimited[j] ? lo + (hi - lo) * u : 2 * u - 1;
      }
      mj_step(m, d);
      if ((i + 1) % episode == 0) {
        mju_copy(d->qpos, m->qpos0, m->nq);
        mju_zero(d->qvel, m->nv);
        d->time = 0;
      }
    }
    const double t = now() - t0;
    if (t < best) best = t;
  }
  printf("%s %.0f\n", mj_versionString(), (double)steps / best);
  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}
