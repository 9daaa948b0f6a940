/* A ball falls freely for 100 steps of 1e-4 s: velocity Verlet is exact for a constant
 * acceleration, so z = z0 - g t^2 / 2 up to rounding (1e-12 m allowed against a fall of
 * 4.9e-4 m: a wrong step or gravity is off by far more). */
#include <asphaltdem/asphaltdem.h>
#include <math.h>
#include <stdio.h>

int main(void)
{
    printf("libasphaltdem %s\n", adem_version());
    adem_world_def wd;
    adem_world_def_init(&wd);
    adem_world *w;
    if (adem_world_create(&w, &wd)) return puts(adem_last_error()), 1;
    adem_material_def md;
    adem_material_def_init(&md);
    int32_t rock;
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    adem_contact_model *lin;
    double x[3] = {0.5, 0.5, 0.5}, z0 = 0.5;
    int64_t id;
    adem_integrator_def idef;
    adem_integrator_def_init(&idef);
    idef.dt = 1e-4;
    adem_integrator *it;
    if (adem_world_add_material(w, &md, &rock) || adem_contact_model_linear_create(&lin, &ld) ||
        adem_world_set_contact_model(w, rock, rock, lin) ||
        adem_world_add_ball(w, rock, x, 1e-3, &id) || adem_integrator_create(&it, w, &idef) ||
        adem_integrator_run_steps(it, 100, NULL, NULL) ||
        adem_world_get_state(w, ADEM_STATE_POSITION, id, 1, x, 3))
        return puts(adem_last_error()), 1;
    double t = 100 * 1e-4, want = z0 - 0.5 * 9.81 * t * t;
    printf("z = %.12f m after %.3f s, expected %.12f m\n", x[2], t, want);
    adem_contact_model_destroy(lin);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return fabs(x[2] - want) < 1e-12 ? 0 : 1;
}
