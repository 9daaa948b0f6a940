/* The rows of tests/harden/test_badinput.c: one probe per public function, with its cases of
 * bad input (S: must return an error status naming the function; V: must return the
 * documented value and name the function in the last error; NOOP: NULL must be accepted;
 * PURE: a function that cannot fail, its value only). Rows are grouped by header. */

/* ================================================================ base.h */

PROBE(p_status_str)
{
    BEGIN;
    PURE(K_RANGE, strcmp(adem_status_str(-999), "unknown status") == 0);
    PURE(K_RANGE, strcmp(adem_status_str(12345), "unknown status") == 0);
    PURE(K_RANGE, strcmp(adem_status_str(ADEM_STATUS_LAST_), "unknown status") == 0);
    END;
}
PROBE(p_status_name)
{
    BEGIN;
    PURE(K_RANGE, strcmp(adem_status_name(-999), "ADEM_UNKNOWN") == 0);
    PURE(K_RANGE, strcmp(adem_status_name(1), "ADEM_UNKNOWN") == 0);
    END;
}
PROBE(p_last_error)
{
    BEGIN;
    PURE(K_ORDER, (adem_clear_error(), adem_last_error()[0] == '\0'));
    END;
}
PROBE(p_clear_error)
{
    BEGIN;
    PURE(K_ORDER, (adem_clear_error(), adem_clear_error(), adem_last_error()[0] == '\0'));
    END;
}
PROBE(p_version)
{
    BEGIN;
    PURE(K_ORDER, adem_version() != NULL && adem_version()[0] != '\0');
    END;
}
PROBE(p_version_number)
{
    BEGIN;
    PURE(K_ORDER, adem_version_number() == ADEM_VERSION_NUMBER);
    END;
}

/* ================================================================ world.h */

PROBE(p_world_def_init)
{
    BEGIN;
    NOOP(adem_world_def_init(NULL));
    END;
}
PROBE(p_world_create)
{
    BEGIN;
    adem_world *o = NULL;
    adem_world_def d, z;
    adem_world_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_world_create(NULL, &d));
    S(K_NULL, adem_world_create(&o, NULL));
    S(K_UNINIT, adem_world_create(&o, &z));
    S(K_NAN, (d.gravity[1] = NAN, adem_world_create(&o, &d)));
    S(K_INF, (d.hi[0] = INFINITY, adem_world_create(&o, &d)));
    S(K_NAN, (d.lo[2] = NAN, adem_world_create(&o, &d)));
    S(K_ZERO, (d.hi[1] = d.lo[1], adem_world_create(&o, &d)));
    S(K_NEG, (d.hi[2] = -1, adem_world_create(&o, &d)));
    S(K_NEG, (d.threads = -1, adem_world_create(&o, &d)));
    S(K_NEG, (d.skin = -1e-3, adem_world_create(&o, &d)));
    S(K_NAN, (d.skin = NAN, adem_world_create(&o, &d)));
    S(K_RANGE, (d.periodic[0] = 2, adem_world_create(&o, &d)));
    S(K_HUGE, (d.lo[0] = -1e300, d.hi[0] = 1e300, adem_world_create(&o, &d)));
    END;
}
PROBE(p_world_destroy)
{
    BEGIN;
    NOOP(adem_world_destroy(NULL));
    END;
}
PROBE(p_world_set_threads)
{
    BEGIN;
    S(K_NULL, adem_world_set_threads(NULL, 1));
    S(K_NEG, adem_world_set_threads(W(f), -1));
    S(K_HUGE, adem_world_set_threads(W(f), 1 << 30));
    END;
}
PROBE(p_world_set_gravity)
{
    BEGIN;
    S(K_NULL, adem_world_set_gravity(NULL, ZERO3));
    S(K_NULL, adem_world_set_gravity(W(f), NULL));
    S(K_NAN, adem_world_set_gravity(W(f), NAN3));
    S(K_INF, adem_world_set_gravity(W(f), INF3));
    END;
}
PROBE(p_material_def_init)
{
    BEGIN;
    NOOP(adem_material_def_init(NULL));
    END;
}
PROBE(p_world_add_material)
{
    BEGIN;
    adem_material_def d, z;
    adem_material_def_init(&d);
    memset(&z, 0, sizeof z);
    int32_t id;
    S(K_NULL, adem_world_add_material(NULL, &d, &id));
    S(K_NULL, adem_world_add_material(W(f), NULL, &id));
    S(K_UNINIT, adem_world_add_material(W(f), &z, &id));
    S(K_NAN, (d.density = NAN, adem_world_add_material(W(f), &d, &id)));
    S(K_INF, (d.density = INFINITY, adem_world_add_material(W(f), &d, &id)));
    S(K_NEG, (d.density = -1, adem_world_add_material(W(f), &d, &id)));
    S(K_ZERO, (d.density = 0, adem_world_add_material(W(f), &d, &id)));
    END;
}
PROBE(p_world_material_count)
{
    BEGIN;
    V(K_NULL, adem_world_material_count(NULL) == 0);
    END;
}
PROBE(p_world_add_ball)
{
    BEGIN;
    int64_t id;
    S(K_NULL, adem_world_add_ball(NULL, 0, ONE3, 0.01, &id));
    S(K_NULL, adem_world_add_ball(W(f), 0, NULL, 0.01, &id));
    S(K_RANGE, adem_world_add_ball(W(f), -1, ONE3, 0.01, &id));
    S(K_RANGE, adem_world_add_ball(W(f), adem_world_material_count(W(f)), ONE3, 0.01, &id));
    S(K_NAN, adem_world_add_ball(W(f), 0, ONE3, NAN, &id));
    S(K_INF, adem_world_add_ball(W(f), 0, ONE3, INFINITY, &id));
    S(K_NEG, adem_world_add_ball(W(f), 0, ONE3, -0.01, &id));
    S(K_ZERO, adem_world_add_ball(W(f), 0, ONE3, 0, &id));
    S(K_HUGE, adem_world_add_ball(W(f), 0, ONE3, 1e300, &id));
    S(K_ZERO, adem_world_add_ball(W(f), 0, ONE3, 1e-300, &id));
    S(K_NAN, adem_world_add_ball(W(f), 0, NAN3, 0.01, &id));
    S(K_INF, adem_world_add_ball(W(f), 0, INF3, 0.01, &id));
    S(K_HUGE, adem_world_add_ball(W(f), 0, HUGE3, 0.01, &id));
    END;
}
PROBE(p_world_add_balls)
{
    BEGIN;
    double pos[6] = {0.1, 0.1, 0.1, 0.2, 0.2, 0.2}, rad[2] = {0.01, 0.01};
    double bpos[6] = {0.1, 0.1, 0.1, 0.2, NAN, 0.2}, brad[2] = {0.01, -1};
    int64_t id;
    S(K_NULL, adem_world_add_balls(NULL, 0, 2, pos, rad, &id));
    S(K_NULL, adem_world_add_balls(W(f), 0, 2, NULL, rad, &id));
    S(K_NULL, adem_world_add_balls(W(f), 0, 2, pos, NULL, &id));
    S(K_ZERO, adem_world_add_balls(W(f), 0, 0, pos, rad, &id));
    S(K_SIZE, adem_world_add_balls(W(f), 0, SIZE_MAX, pos, rad, &id));
    S(K_SIZE, adem_world_add_balls(W(f), 0, OVER, pos, rad, &id));
    S(K_RANGE, adem_world_add_balls(W(f), 7, 2, pos, rad, &id));
    S(K_NAN, adem_world_add_balls(W(f), 0, 2, bpos, rad, &id));
    S(K_NEG, adem_world_add_balls(W(f), 0, 2, pos, brad, &id));
    S(K_HUGE, (rad[1] = 1e300, adem_world_add_balls(W(f), 0, 2, pos, rad, &id)));
    S(K_HUGE, (pos[4] = 1e300, adem_world_add_balls(W(f), 0, 2, pos, rad, &id)));
    END;
}
PROBE(p_clump_def_init)
{
    BEGIN;
    NOOP(adem_clump_def_init(NULL));
    END;
}
PROBE(p_world_add_clump)
{
    BEGIN;
    adem_clump_def d, z;
    adem_clump_def_init(&d);
    memset(&z, 0, sizeof z);
    double pp[6] = {0.3, 0.3, 0.3, 0.31, 0.3, 0.3}, pr[2] = {0.01, 0.01};
    d.n_pebbles = 2, d.pebble_pos = pp, d.pebble_radius = pr, d.resolution = 16;
    int64_t id;
    S(K_NULL, adem_world_add_clump(NULL, &d, &id));
    S(K_NULL, adem_world_add_clump(W(f), NULL, &id));
    S(K_UNINIT, adem_world_add_clump(W(f), &z, &id));
    S(K_NULL, (d.pebble_pos = NULL, adem_world_add_clump(W(f), &d, &id)));
    S(K_NULL, (d.pebble_radius = NULL, adem_world_add_clump(W(f), &d, &id)));
    S(K_ZERO, (d.n_pebbles = 0, adem_world_add_clump(W(f), &d, &id)));
    S(K_SIZE, (d.n_pebbles = SIZE_MAX, adem_world_add_clump(W(f), &d, &id)));
    S(K_SIZE, (d.n_pebbles = OVER, adem_world_add_clump(W(f), &d, &id)));
    S(K_RANGE, (d.material = 5, adem_world_add_clump(W(f), &d, &id)));
    S(K_RANGE, (d.resolution = 0, adem_world_add_clump(W(f), &d, &id)));
    S(K_HUGE, (d.resolution = 1 << 30, adem_world_add_clump(W(f), &d, &id)));
    S(K_NAN, (pr[1] = NAN, adem_world_add_clump(W(f), &d, &id)));
    S(K_NEG, (pr[0] = -1, adem_world_add_clump(W(f), &d, &id)));
    S(K_ZERO, (pr[0] = 1e-300, adem_world_add_clump(W(f), &d, &id)));
    S(K_HUGE, (pr[0] = pr[1] = 1e200, adem_world_add_clump(W(f), &d, &id)));
    S(K_INF, (pp[3] = INFINITY, adem_world_add_clump(W(f), &d, &id)));
    S(K_HUGE, (pp[0] = -1e200, pp[3] = 1e200, adem_world_add_clump(W(f), &d, &id)));
    END;
}
PROBE(p_world_add_clumps)
{
    BEGIN;
    adem_clump_def d[2], z;
    adem_clump_def_init(&d[0]);
    memset(&z, 0, sizeof z);
    double pp[6] = {0.3, 0.3, 0.3, 0.31, 0.3, 0.3}, pr[2] = {0.01, 0.01};
    d[0].n_pebbles = 2, d[0].pebble_pos = pp, d[0].pebble_radius = pr, d[0].resolution = 16;
    d[1] = d[0];
    int64_t id;
    S(K_NULL, adem_world_add_clumps(&id, NULL, d, 2));
    S(K_NULL, adem_world_add_clumps(&id, W(f), NULL, 2));
    S(K_UNINIT, (d[1] = z, adem_world_add_clumps(&id, W(f), d, 2)));
    S(K_NULL, (d[1] = d[0], d[1].pebble_pos = NULL, adem_world_add_clumps(&id, W(f), d, 2)));
    S(K_ZERO, (d[1] = d[0], d[1].n_pebbles = 0, adem_world_add_clumps(&id, W(f), d, 2)));
    S(K_SIZE, (d[1] = d[0], d[1].n_pebbles = SIZE_MAX, adem_world_add_clumps(&id, W(f), d, 2)));
    S(K_RANGE, (d[1] = d[0], d[1].material = 5, adem_world_add_clumps(&id, W(f), d, 2)));
    S(K_NAN, (d[1] = d[0], pr[1] = NAN, adem_world_add_clumps(&id, W(f), d, 2)));
    S(K_HUGE, (pr[0] = pr[1] = 1e200, adem_world_add_clumps(&id, W(f), d, 2)));
    END;
}
PROBE(p_world_body_mass_props)
{
    BEGIN;
    adem_mass_props m;
    S(K_NULL, adem_world_body_mass_props(NULL, 0, &m));
    S(K_NULL, adem_world_body_mass_props(W(f), 0, NULL));
    S(K_RANGE, adem_world_body_mass_props(W(f), -1, &m));
    S(K_RANGE, adem_world_body_mass_props(W(f), adem_world_body_count(W(f)), &m));
    S(K_RANGE, adem_world_body_mass_props(W(f), INT64_MAX, &m));
    END;
}
PROBE(p_world_body_count)
{
    BEGIN;
    V(K_NULL, adem_world_body_count(NULL) == 0);
    END;
}
PROBE(p_world_sphere_count)
{
    BEGIN;
    V(K_NULL, adem_world_sphere_count(NULL) == 0);
    END;
}
PROBE(p_world_body_info)
{
    BEGIN;
    adem_body_kind k;
    int32_t m, n;
    S(K_NULL, adem_world_body_info(NULL, 0, &k, &m, &n));
    S(K_RANGE, adem_world_body_info(W(f), -1, &k, &m, &n));
    S(K_RANGE, adem_world_body_info(W(f), adem_world_body_count(W(f)), &k, &m, &n));
    S(K_RANGE, adem_world_body_info(W(f), INT64_MIN, &k, &m, &n));
    END;
}
PROBE(p_state_width)
{
    BEGIN;
    V(K_RANGE, adem_state_width((adem_state_field)-1) == 0);
    V(K_RANGE, adem_state_width((adem_state_field)99) == 0);
    END;
}
PROBE(p_world_get_state)
{
    BEGIN;
    double buf[40];
    S(K_NULL, adem_world_get_state(NULL, ADEM_STATE_POSITION, 0, 1, buf, 40));
    S(K_NULL, adem_world_get_state(W(f), ADEM_STATE_POSITION, 0, 1, NULL, 40));
    S(K_RANGE, adem_world_get_state(W(f), (adem_state_field)42, 0, 1, buf, 40));
    S(K_RANGE, adem_world_get_state(W(f), ADEM_STATE_POSITION, -1, 1, buf, 40));
    S(K_RANGE, adem_world_get_state(W(f), ADEM_STATE_POSITION, 0, adem_world_body_count(W(f)) + 1, buf, 40));
    S(K_NEG, adem_world_get_state(W(f), ADEM_STATE_POSITION, 0, -1, buf, 40));
    S(K_RANGE, adem_world_get_state(W(f), ADEM_STATE_POSITION, INT64_MAX, 1, buf, 40));
    S(K_RANGE, adem_world_get_state(W(f), ADEM_STATE_POSITION, 1, INT64_MAX, buf, 40));
    S(K_ZERO, adem_world_get_state(W(f), ADEM_STATE_POSITION, 0, 9, buf, 26));
    S(K_ZERO, adem_world_get_state(W(f), ADEM_STATE_POSITION, 0, 1, buf, 0));
    END;
}
PROBE(p_world_spheres_get)
{
    BEGIN;
    double pos[60], r[20];
    size_t n;
    S(K_NULL, adem_world_spheres_get(pos, r, NULL, NULL, NULL, 20, &n, NULL));
    S(K_NULL, adem_world_spheres_get(pos, r, NULL, NULL, NULL, 20, NULL, W(f)));
    S(K_ZERO, adem_world_spheres_get(pos, r, NULL, NULL, NULL, 0, &n, W(f)));
    S(K_ZERO, adem_world_spheres_get(pos, r, NULL, NULL, NULL, 9, &n, W(f)));
    END;
}
PROBE(p_world_set_state)
{
    BEGIN;
    double in[40];
    for (int k = 0; k < 40; ++k) in[k] = 0.1;
    S(K_NULL, adem_world_set_state(NULL, ADEM_STATE_POSITION, 0, 1, in));
    S(K_NULL, adem_world_set_state(W(f), ADEM_STATE_POSITION, 0, 1, NULL));
    S(K_RANGE, adem_world_set_state(W(f), (adem_state_field)-3, 0, 1, in));
    S(K_RANGE, adem_world_set_state(W(f), ADEM_STATE_FORCE, 0, 1, in));
    S(K_RANGE, adem_world_set_state(W(f), ADEM_STATE_MASS, 0, 1, in));
    S(K_RANGE, adem_world_set_state(W(f), ADEM_STATE_POSITION, adem_world_body_count(W(f)) - 1, 2, in));
    S(K_NEG, adem_world_set_state(W(f), ADEM_STATE_POSITION, -2, 1, in));
    S(K_NEG, adem_world_set_state(W(f), ADEM_STATE_POSITION, 0, -1, in));
    S(K_RANGE, adem_world_set_state(W(f), ADEM_STATE_POSITION, 2, INT64_MAX, in));
    S(K_NAN, (in[4] = NAN, adem_world_set_state(W(f), ADEM_STATE_POSITION, 0, 2, in)));
    S(K_INF, (in[0] = INFINITY, adem_world_set_state(W(f), ADEM_STATE_VELOCITY, 0, 1, in)));
    S(K_NAN, (in[2] = NAN, adem_world_set_state(W(f), ADEM_STATE_ANGVEL, 0, 1, in)));
    S(K_ZERO, (in[0] = in[1] = in[2] = in[3] = 0,
               adem_world_set_state(W(f), ADEM_STATE_ORIENTATION, 0, 1, in)));
    S(K_NAN, (in[1] = NAN, adem_world_set_state(W(f), ADEM_STATE_ORIENTATION, 8, 1, in)));
    S(K_HUGE, (in[0] = 1e300, adem_world_set_state(W(f), ADEM_STATE_POSITION, 0, 1, in)));
    END;
}
PROBE(p_world_set_external_force)
{
    BEGIN;
    S(K_NULL, adem_world_set_external_force(NULL, 0, ZERO3, NULL));
    S(K_NULL, adem_world_set_external_force(W(f), 0, NULL, NULL));
    S(K_RANGE, adem_world_set_external_force(W(f), adem_world_body_count(W(f)), ZERO3, NULL));
    S(K_RANGE, adem_world_set_external_force(W(f), -1, ZERO3, NULL));
    S(K_NAN, adem_world_set_external_force(W(f), 0, NAN3, NULL));
    S(K_INF, adem_world_set_external_force(W(f), 0, ZERO3, INF3));
    END;
}
PROBE(p_world_set_fixed)
{
    BEGIN;
    S(K_NULL, adem_world_set_fixed(NULL, 0, 1));
    S(K_RANGE, adem_world_set_fixed(W(f), adem_world_body_count(W(f)), 1));
    S(K_RANGE, adem_world_set_fixed(W(f), -5, 0));
    S(K_RANGE, adem_world_set_fixed(W(f), 0, 2));
    S(K_NEG, adem_world_set_fixed(W(f), 0, -1));
    END;
}
PROBE(p_world_get_stats)
{
    BEGIN;
    adem_world_stats s;
    S(K_NULL, adem_world_get_stats(NULL, &s));
    S(K_NULL, adem_world_get_stats(W(f), NULL));
    END;
}
PROBE(p_world_get_timings)
{
    BEGIN;
    adem_world_timings t;
    S(K_NULL, adem_world_get_timings(NULL, &t));
    S(K_NULL, adem_world_get_timings(W(f), NULL));
    END;
}
PROBE(p_world_reset_timings)
{
    BEGIN;
    S(K_NULL, adem_world_reset_timings(NULL));
    END;
}
PROBE(p_world_state_hash)
{
    BEGIN;
    V(K_NULL, adem_world_state_hash(NULL) == 0xCBF29CE484222325ull);
    END;
}
PROBE(p_world_state_copy)
{
    BEGIN;
    S(K_NULL, adem_world_state_copy(NULL, W(f), 1.0));
    S(K_NULL, adem_world_state_copy(W(f), NULL, 1.0));
    S(K_ORDER, adem_world_state_copy(W(f), W(f), 1.0));
    S(K_ZERO, adem_world_state_copy(W(f), W(f), 0.0));
    S(K_NAN, adem_world_state_copy(W(f), W(f), NAN));
    S(K_NEG, adem_world_state_copy(W(f), W(f), -1.0));
    S(K_INF, adem_world_state_copy(W(f), W(f), INFINITY));
    END;
}
PROBE(p_world_time_set)
{
    BEGIN;
    S(K_NULL, adem_world_time_set(NULL, 0.0));
    S(K_NAN, adem_world_time_set(W(f), NAN));
    S(K_INF, adem_world_time_set(W(f), INFINITY));
    S(K_NEG, adem_world_time_set(W(f), -1.0));
    END;
}
PROBE(p_world_get_contacts)
{
    BEGIN;
    adem_contact_info c[4];
    size_t n;
    S(K_NULL, adem_world_get_contacts(NULL, c, 4, &n));
    S(K_NULL, adem_world_get_contacts(W(f), c, 4, NULL));
    S(K_ZERO, (adem_integrator_run_steps(IT(f), 1, NULL, NULL),
               adem_world_get_contacts(W(f), c, 0, &n)));
    END;
}

/* ================================================================ contact.h */

PROBE(p_linear_def_init)
{
    BEGIN;
    NOOP(adem_linear_def_init(NULL));
    END;
}
PROBE(p_contact_model_linear_create)
{
    BEGIN;
    adem_contact_model *o = NULL;
    adem_linear_def d, z;
    adem_linear_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_contact_model_linear_create(NULL, &d));
    S(K_NULL, adem_contact_model_linear_create(&o, NULL));
    S(K_UNINIT, adem_contact_model_linear_create(&o, &z));
    S(K_NAN, (d.kn = NAN, adem_contact_model_linear_create(&o, &d)));
    S(K_INF, (d.kn = INFINITY, adem_contact_model_linear_create(&o, &d)));
    S(K_ZERO, (d.kn = 0, adem_contact_model_linear_create(&o, &d)));
    S(K_NEG, (d.ks = -1, adem_contact_model_linear_create(&o, &d)));
    S(K_NEG, (d.friction = -0.1, adem_contact_model_linear_create(&o, &d)));
    S(K_NAN, (d.friction = NAN, adem_contact_model_linear_create(&o, &d)));
    S(K_NEG, (d.damping = -1, adem_contact_model_linear_create(&o, &d)));
    S(K_RANGE, (d.damping_mode = ADEM_DAMPING_RESTITUTION, d.damping = 1.5,
                adem_contact_model_linear_create(&o, &d)));
    S(K_ZERO, (d.damping_mode = ADEM_DAMPING_RESTITUTION, d.damping = 0,
               adem_contact_model_linear_create(&o, &d)));
    S(K_RANGE, (d.damping_mode = (adem_damping_mode)9, adem_contact_model_linear_create(&o, &d)));
    S(K_RANGE, (d.stiffness_mode = (adem_stiffness_mode)9,
                adem_contact_model_linear_create(&o, &d)));
    S(K_NEG, (d.stiffness_mode = ADEM_STIFFNESS_MODULUS, d.emod = -1,
              adem_contact_model_linear_create(&o, &d)));
    S(K_ZERO, (d.stiffness_mode = ADEM_STIFFNESS_MODULUS, d.kratio = 0,
               adem_contact_model_linear_create(&o, &d)));
    S(K_RANGE, (d.clip_attraction = 3, adem_contact_model_linear_create(&o, &d)));
    END;
}
PROBE(p_contact_model_destroy)
{
    BEGIN;
    NOOP(adem_contact_model_destroy(NULL));
    END;
}
PROBE(p_contact_model_law)
{
    BEGIN;
    V(K_NULL, adem_contact_model_law(NULL) == ADEM_LAW_NONE);
    END;
}
PROBE(p_world_set_contact_model)
{
    BEGIN;
    S(K_NULL, adem_world_set_contact_model(NULL, 0, 0, NULL));
    S(K_RANGE, adem_world_set_contact_model(W(f), -1, 0, f->lin));
    S(K_RANGE, adem_world_set_contact_model(W(f), 0, 2, f->lin));
    S(K_RANGE, adem_world_set_contact_model(W(f), INT32_MAX, INT32_MAX, NULL));
    END;
}
PROBE(p_burgers_def_init)
{
    BEGIN;
    NOOP(adem_burgers_def_init(NULL));
    END;
}
PROBE(p_contact_model_burgers_create)
{
    BEGIN;
    adem_contact_model *o = NULL;
    adem_burgers_def d, z;
    adem_burgers_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_contact_model_burgers_create(NULL, &d));
    S(K_NULL, adem_contact_model_burgers_create(&o, NULL));
    S(K_UNINIT, adem_contact_model_burgers_create(&o, &z));
    S(K_NAN, (d.K_mn = NAN, adem_contact_model_burgers_create(&o, &d)));
    S(K_INF, (d.K_mn = d.C_mn = d.K_kn = INFINITY, adem_contact_model_burgers_create(&o, &d)));
    S(K_ZERO, (d.K_ms = 0, adem_contact_model_burgers_create(&o, &d)));
    S(K_NEG, (d.C_mn = -1, adem_contact_model_burgers_create(&o, &d)));
    S(K_NEG, (d.K_kn = -1, adem_contact_model_burgers_create(&o, &d)));
    S(K_NAN, (d.C_kn = NAN, adem_contact_model_burgers_create(&o, &d)));
    S(K_INF, (d.C_ks = INFINITY, adem_contact_model_burgers_create(&o, &d)));
    S(K_NEG, (d.friction = -1, adem_contact_model_burgers_create(&o, &d)));
    S(K_NEG, (d.tensile_strength = -1, adem_contact_model_burgers_create(&o, &d)));
    S(K_NAN, (d.shear_strength = NAN, adem_contact_model_burgers_create(&o, &d)));
    S(K_RANGE, (d.tension_mode = (adem_tension_mode)7, adem_contact_model_burgers_create(&o, &d)));
    S(K_RANGE, (d.kelvin_update = (adem_kelvin_update)-1,
                adem_contact_model_burgers_create(&o, &d)));
    END;
}
PROBE(p_world_bond_contacts)
{
    BEGIN;
    int64_t n;
    S(K_NULL, adem_world_bond_contacts(NULL, 0, 0, 0.0, &n));
    S(K_RANGE, adem_world_bond_contacts(W(f), 0, 3, 0.0, &n));
    S(K_RANGE, adem_world_bond_contacts(W(f), -1, 0, 0.0, &n));
    S(K_ORDER, adem_world_bond_contacts(W(f), 0, 0, 0.0, &n)); /* a linear model */
    S(K_NEG, (adem_world_set_contact_model(W(f), 0, 0, BUR(f)),
              adem_world_bond_contacts(W(f), 0, 0, -1e-3, &n)));
    S(K_NAN, (adem_world_set_contact_model(W(f), 0, 0, BUR(f)),
              adem_world_bond_contacts(W(f), 0, 0, NAN, &n)));
    S(K_INF, (adem_world_set_contact_model(W(f), 0, 0, BUR(f)),
              adem_world_bond_contacts(W(f), 0, 0, INFINITY, &n)));
    S(K_ORDER, (adem_world_set_contact_model(W(f), 0, 0, NULL),
                adem_world_bond_contacts(W(f), 0, 0, 0.0, &n))); /* no model */
    END;
}
PROBE(p_world_bond_counts)
{
    BEGIN;
    int64_t a, b;
    S(K_NULL, adem_world_bond_counts(NULL, &a, &b));
    END;
}
PROBE(p_world_bonds_add)
{
    BEGIN;
    int64_t n, ids[4] = {0, 1, 0, 1}, bad[2] = {0, 1000000};
    S(K_NULL, adem_world_bonds_add(&n, NULL, ids, 2));
    S(K_NULL, adem_world_bonds_add(&n, W(f), NULL, 2));
    S(K_SIZE, adem_world_bonds_add(&n, W(f), ids, OVER));
    S(K_RANGE, adem_world_bonds_add(&n, W(f), bad, 1));
    S(K_NEG, (bad[1] = -1, adem_world_bonds_add(&n, W(f), bad, 1)));
    S(K_ORDER, adem_world_bonds_add(&n, W(f), ids, 1)); /* a linear model on the pair */
    END;
}
PROBE(p_world_contact_states_get)
{
    BEGIN;
    adem_contact_state c[4];
    size_t n;
    S(K_NULL, adem_world_contact_states_get(c, 4, NULL, W(f)));
    S(K_NULL, adem_world_contact_states_get(c, 4, &n, NULL));
    END;
}
PROBE(p_world_contact_states_set)
{
    BEGIN;
    adem_contact_state c[2];
    memset(c, 0, sizeof c);
    c[0].sphere[0] = 0, c[0].sphere[1] = 1, c[0].law = ADEM_LAW_LINEAR, c[0].width = 3;
    c[1] = c[0], c[1].sphere[1] = 2;
    size_t n;
    S(K_NULL, adem_world_contact_states_set(&n, NULL, c, 2));
    S(K_NULL, adem_world_contact_states_set(&n, W(f), NULL, 2));
    S(K_SIZE, adem_world_contact_states_set(&n, W(f), c, OVER));
    S(K_NAN, (c[1].state[1] = NAN, adem_world_contact_states_set(&n, W(f), c, 2)));
    S(K_INF, (c[1].state[1] = INFINITY, adem_world_contact_states_set(&n, W(f), c, 2)));
    c[1].state[1] = 0.0;
    S(K_RANGE, (c[1].sphere[1] = 1000000, adem_world_contact_states_set(&n, W(f), c, 2)));
    S(K_NEG, (c[1].sphere[0] = -1, adem_world_contact_states_set(&n, W(f), c, 2)));
    S(K_ORDER, (c[1].sphere[0] = 3, c[1].sphere[1] = 2,
                adem_world_contact_states_set(&n, W(f), c, 2)));
    S(K_RANGE, (c[1].sphere[0] = 1, c[1].image[2] = 5000,
                adem_world_contact_states_set(&n, W(f), c, 2)));
    S(K_HUGE, (c[1].image[2] = 0, c[1].width = 1 << 30,
               adem_world_contact_states_set(&n, W(f), c, 2)));
    END;
}
PROBE(p_world_contact_law_get)
{
    BEGIN;
    adem_contact_law law;
    S(K_NULL, adem_world_contact_law_get(NULL, W(f), 0, 0));
    S(K_NULL, adem_world_contact_law_get(&law, NULL, 0, 0));
    S(K_RANGE, adem_world_contact_law_get(&law, W(f), 0, 7));
    S(K_NEG, adem_world_contact_law_get(&law, W(f), -1, 0));
    END;
}

/* ================================================================ integrator.h */

static int stop_fn(adem_world *w, int64_t step, double t, void *u)
{
    (void)w, (void)step, (void)t, (void)u;
    return 1;
}

/* a world of its own whose ball flies off at 1e12 m/s: its runs stop as unstable */
static adem_integrator *UNSTABLE(fx *f)
{
    if (f->uit) return f->uit;
    f->uw = make_world();
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    MUST(adem_integrator_create(&f->uit, f->uw, &id));
    const double v[3] = {1e12, 0, 0};
    MUST(adem_world_set_state(f->uw, ADEM_STATE_VELOCITY, 0, 1, v));
    if (adem_integrator_run_steps(f->uit, 3, NULL, NULL) != ADEM_ERR_UNSTABLE)
        setup_fail("the unstable world");
    return f->uit;
}

PROBE(p_integrator_def_init)
{
    BEGIN;
    NOOP(adem_integrator_def_init(NULL));
    END;
}
PROBE(p_integrator_create)
{
    BEGIN;
    adem_integrator *o = NULL;
    adem_integrator_def d, z;
    adem_integrator_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_integrator_create(NULL, W(f), &d));
    S(K_NULL, adem_integrator_create(&o, NULL, &d));
    S(K_NULL, adem_integrator_create(&o, W(f), NULL));
    S(K_UNINIT, adem_integrator_create(&o, W(f), &z));
    S(K_NEG, (d.dt = -1, adem_integrator_create(&o, W(f), &d)));
    S(K_NAN, (d.dt = NAN, adem_integrator_create(&o, W(f), &d)));
    S(K_INF, (d.dt = INFINITY, adem_integrator_create(&o, W(f), &d)));
    S(K_ZERO, (d.safety = 0, adem_integrator_create(&o, W(f), &d)));
    S(K_HUGE, (d.safety = 1e300, adem_integrator_create(&o, W(f), &d)));
    S(K_NEG, (d.auto_dt_interval = -1, adem_integrator_create(&o, W(f), &d)));
    S(K_RANGE, (d.local_damping = 1.5, adem_integrator_create(&o, W(f), &d)));
    S(K_NAN, (d.local_damping = NAN, adem_integrator_create(&o, W(f), &d)));
    S(K_RANGE, (d.density_scaling = 7, adem_integrator_create(&o, W(f), &d)));
    S(K_NEG, (d.max_speed = -1, adem_integrator_create(&o, W(f), &d)));
    S(K_RANGE, (d.plane_axis = 3, adem_integrator_create(&o, W(f), &d)));
    S(K_RANGE, (d.plane_axis = -2, adem_integrator_create(&o, W(f), &d)));
    S(K_NEG, (d.min_body_mass = -1, adem_integrator_create(&o, W(f), &d)));
    END;
}
PROBE(p_integrator_destroy)
{
    BEGIN;
    NOOP(adem_integrator_destroy(NULL));
    END;
}
PROBE(p_integrator_run_steps)
{
    BEGIN;
    S(K_NULL, adem_integrator_run_steps(NULL, 1, NULL, NULL));
    S(K_NEG, adem_integrator_run_steps(IT(f), -1, NULL, NULL));
    S(K_ORDER, adem_integrator_run_steps(IT(f), 2, stop_fn, NULL)); /* the callback stops */
    S(K_ORDER, adem_integrator_run_steps(UNSTABLE(f), 1, NULL, NULL));
    END;
}
PROBE(p_integrator_run_until)
{
    BEGIN;
    S(K_NULL, adem_integrator_run_until(NULL, 1.0, NULL, NULL));
    S(K_NAN, adem_integrator_run_until(IT(f), NAN, NULL, NULL));
    S(K_INF, adem_integrator_run_until(IT(f), INFINITY, NULL, NULL));
    S(K_HUGE, adem_integrator_run_until(IT(f), 1e300, NULL, NULL));
    S(K_ORDER, adem_integrator_run_until(UNSTABLE(f), 1.0, NULL, NULL));
    END;
}
PROBE(p_integrator_dt)
{
    BEGIN;
    V(K_NULL, adem_integrator_dt(NULL) == 0.0);
    END;
}
PROBE(p_integrator_set_dt)
{
    BEGIN;
    S(K_NULL, adem_integrator_set_dt(NULL, 1e-6));
    S(K_NEG, adem_integrator_set_dt(IT(f), -1e-6));
    S(K_NAN, adem_integrator_set_dt(IT(f), NAN));
    S(K_INF, adem_integrator_set_dt(IT(f), INFINITY));
    END;
}
PROBE(p_integrator_critical_dt)
{
    BEGIN;
    double d;
    S(K_NULL, adem_integrator_critical_dt(NULL, &d));
    S(K_NULL, adem_integrator_critical_dt(IT(f), NULL));
    END;
}
PROBE(p_integrator_mass_scaling_get)
{
    BEGIN;
    double a, b;
    S(K_NULL, adem_integrator_mass_scaling_get(&a, &b, NULL));
    S(K_NULL, adem_integrator_mass_scaling_get(NULL, &b, IT(f)));
    END;
}

/* ================================================================ fixture.h */

PROBE(p_plane_def_init)
{
    BEGIN;
    NOOP(adem_plane_def_init(NULL));
    END;
}
PROBE(p_fixture_plane_create)
{
    BEGIN;
    adem_fixture *o = NULL;
    adem_plane_def d, z;
    adem_plane_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_fixture_plane_create(NULL, W(f), &d));
    S(K_NULL, adem_fixture_plane_create(&o, NULL, &d));
    S(K_NULL, adem_fixture_plane_create(&o, W(f), NULL));
    S(K_UNINIT, adem_fixture_plane_create(&o, W(f), &z));
    S(K_NAN, (d.point[0] = NAN, adem_fixture_plane_create(&o, W(f), &d)));
    S(K_ZERO, (d.normal[2] = 0, adem_fixture_plane_create(&o, W(f), &d)));
    S(K_INF, (d.normal[0] = INFINITY, adem_fixture_plane_create(&o, W(f), &d)));
    S(K_NAN, (d.velocity[1] = NAN, adem_fixture_plane_create(&o, W(f), &d)));
    S(K_RANGE, (d.material = 9, adem_fixture_plane_create(&o, W(f), &d)));
    S(K_NEG, (d.half_extent[0] = -1, adem_fixture_plane_create(&o, W(f), &d)));
    S(K_INF, (d.half_extent[1] = INFINITY, adem_fixture_plane_create(&o, W(f), &d)));
    S(K_HUGE, (d.normal[2] = 1e300, d.normal[0] = 1e300, adem_fixture_plane_create(&o, W(f), &d)));
    S(K_ZERO, (d.normal[2] = 1e-300, adem_fixture_plane_create(&o, W(f), &d)));
    END;
}
PROBE(p_fixture_box_create)
{
    BEGIN;
    adem_fixture *o = NULL;
    const double hi[3] = {1, 1, 1};
    S(K_NULL, adem_fixture_box_create(NULL, W(f), ZERO3, hi, 1));
    S(K_NULL, adem_fixture_box_create(&o, NULL, ZERO3, hi, 1));
    S(K_NULL, adem_fixture_box_create(&o, W(f), NULL, hi, 1));
    S(K_NULL, adem_fixture_box_create(&o, W(f), ZERO3, NULL, 1));
    S(K_NAN, adem_fixture_box_create(&o, W(f), NAN3, hi, 1));
    S(K_INF, adem_fixture_box_create(&o, W(f), ZERO3, INF3, 1));
    S(K_ZERO, adem_fixture_box_create(&o, W(f), ZERO3, ZERO3, 1));
    S(K_NEG, adem_fixture_box_create(&o, W(f), hi, ZERO3, 1));
    S(K_RANGE, adem_fixture_box_create(&o, W(f), ZERO3, hi, 2));
    S(K_RANGE, adem_fixture_box_create(&o, W(f), ZERO3, hi, -1));
    END;
}
PROBE(p_fixture_user_create)
{
    BEGIN;
    adem_fixture *o = NULL;
    S(K_NULL, adem_fixture_user_create(NULL, W(f), user_fn, NULL));
    S(K_NULL, adem_fixture_user_create(&o, NULL, user_fn, NULL));
    S(K_NULL, adem_fixture_user_create(&o, W(f), NULL, NULL));
    END;
}
PROBE(p_fixture_set_user_free)
{
    BEGIN;
    S(K_NULL, adem_fixture_set_user_free(NULL, free));
    S(K_ORDER, adem_fixture_set_user_free(PLANE(f), free));
    S(K_ORDER, adem_fixture_set_user_free(BOX(f), NULL));
    END;
}
PROBE(p_fixture_user_info)
{
    BEGIN;
    adem_fixture_fn fn;
    void *u;
    S(K_NULL, adem_fixture_user_info(NULL, &fn, &u));
    S(K_ORDER, adem_fixture_user_info(PLANE(f), &fn, &u));
    S(K_ORDER, adem_fixture_user_info(CYL(f), &fn, &u));
    END;
}
PROBE(p_fixture_destroy)
{
    BEGIN;
    NOOP(adem_fixture_destroy(NULL));
    END;
}
PROBE(p_fixture_set_velocity)
{
    BEGIN;
    S(K_NULL, adem_fixture_set_velocity(NULL, ZERO3));
    S(K_NULL, adem_fixture_set_velocity(PLANE(f), NULL));
    S(K_NAN, adem_fixture_set_velocity(PLANE(f), NAN3));
    S(K_INF, adem_fixture_set_velocity(BOX(f), INF3));
    S(K_ORDER, adem_fixture_set_velocity(USER(f), ZERO3));
    END;
}
PROBE(p_fixture_translate)
{
    BEGIN;
    S(K_NULL, adem_fixture_translate(NULL, ZERO3));
    S(K_NULL, adem_fixture_translate(PLANE(f), NULL));
    S(K_NAN, adem_fixture_translate(PLANE(f), NAN3));
    S(K_INF, adem_fixture_translate(CYL(f), INF3));
    S(K_HUGE, adem_fixture_translate(CYL(f), HUGE3));
    S(K_ORDER, adem_fixture_translate(USER(f), ZERO3));
    END;
}
PROBE(p_fixture_position)
{
    BEGIN;
    double o[3];
    S(K_NULL, adem_fixture_position(NULL, 0, o));
    S(K_NULL, adem_fixture_position(PLANE(f), 0, NULL));
    S(K_RANGE, adem_fixture_position(PLANE(f), 1, o));
    S(K_RANGE, adem_fixture_position(BOX(f), 6, o));
    S(K_NEG, adem_fixture_position(BOX(f), -1, o));
    S(K_ORDER, adem_fixture_position(USER(f), 0, o));
    END;
}
PROBE(p_fixture_wall_force)
{
    BEGIN;
    double o[3];
    S(K_NULL, adem_fixture_wall_force(NULL, 0, o));
    S(K_NULL, adem_fixture_wall_force(PLANE(f), 0, NULL));
    S(K_RANGE, adem_fixture_wall_force(PLANE(f), 1, o));
    S(K_RANGE, adem_fixture_wall_force(BOX(f), 6, o));
    S(K_NEG, adem_fixture_wall_force(CYL(f), -1, o));
    S(K_ORDER, adem_fixture_wall_force(USER(f), 0, o));
    END;
}
PROBE(p_fixture_contact_count)
{
    BEGIN;
    int64_t o;
    S(K_NULL, adem_fixture_contact_count(NULL, 0, &o));
    S(K_NULL, adem_fixture_contact_count(PLANE(f), 0, NULL));
    S(K_RANGE, adem_fixture_contact_count(BOX(f), 6, &o));
    S(K_NEG, adem_fixture_contact_count(BOX(f), INT32_MIN, &o));
    S(K_ORDER, adem_fixture_contact_count(USER(f), 0, &o));
    END;
}
PROBE(p_cylinder_def_init)
{
    BEGIN;
    NOOP(adem_cylinder_def_init(NULL));
    END;
}
PROBE(p_fixture_cylinder_create)
{
    BEGIN;
    adem_fixture *o = NULL;
    adem_cylinder_def d, z;
    adem_cylinder_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_fixture_cylinder_create(NULL, W(f), &d));
    S(K_NULL, adem_fixture_cylinder_create(&o, NULL, &d));
    S(K_NULL, adem_fixture_cylinder_create(&o, W(f), NULL));
    S(K_UNINIT, adem_fixture_cylinder_create(&o, W(f), &z));
    S(K_NAN, (d.centre[1] = NAN, adem_fixture_cylinder_create(&o, W(f), &d)));
    S(K_ZERO, (d.axis[1] = 0, adem_fixture_cylinder_create(&o, W(f), &d)));
    S(K_INF, (d.axis[2] = INFINITY, adem_fixture_cylinder_create(&o, W(f), &d)));
    S(K_ZERO, (d.radius = 0, adem_fixture_cylinder_create(&o, W(f), &d)));
    S(K_NEG, (d.half_length = -1, adem_fixture_cylinder_create(&o, W(f), &d)));
    S(K_INF, (d.radius = INFINITY, adem_fixture_cylinder_create(&o, W(f), &d)));
    S(K_NAN, (d.velocity[0] = NAN, adem_fixture_cylinder_create(&o, W(f), &d)));
    S(K_INF, (d.angular_velocity[2] = -INFINITY, adem_fixture_cylinder_create(&o, W(f), &d)));
    S(K_RANGE, (d.material = 2, adem_fixture_cylinder_create(&o, W(f), &d)));
    S(K_HUGE, (d.radius = 1e300, adem_fixture_cylinder_create(&o, W(f), &d)));
    END;
}
PROBE(p_fixture_angular_velocity_set)
{
    BEGIN;
    S(K_NULL, adem_fixture_angular_velocity_set(NULL, ZERO3));
    S(K_NULL, adem_fixture_angular_velocity_set(CYL(f), NULL));
    S(K_NAN, adem_fixture_angular_velocity_set(CYL(f), NAN3));
    S(K_INF, adem_fixture_angular_velocity_set(PLANE(f), INF3));
    S(K_ORDER, adem_fixture_angular_velocity_set(USER(f), ZERO3));
    END;
}
PROBE(p_fixture_wall_torque_get)
{
    BEGIN;
    double o[3];
    S(K_NULL, adem_fixture_wall_torque_get(o, NULL, 0));
    S(K_NULL, adem_fixture_wall_torque_get(NULL, CYL(f), 0));
    S(K_RANGE, adem_fixture_wall_torque_get(o, CYL(f), 1));
    S(K_RANGE, adem_fixture_wall_torque_get(o, BOX(f), 6));
    S(K_NEG, adem_fixture_wall_torque_get(o, BOX(f), -1));
    S(K_ORDER, adem_fixture_wall_torque_get(o, USER(f), 0));
    END;
}
PROBE(p_fixture_contacts_get)
{
    BEGIN;
    adem_wall_contact_info c[2];
    size_t n;
    S(K_NULL, adem_fixture_contacts_get(c, 2, &n, NULL));
    S(K_NULL, adem_fixture_contacts_get(c, 2, NULL, PLANE(f)));
    S(K_ZERO, (adem_world_add_ball(W(f), 0, (double[3]){0.5, 0.5, 0.005}, 0.01, NULL),
               PLANE(f), adem_integrator_run_steps(IT(f), 1, NULL, NULL),
               adem_fixture_contacts_get(c, 0, &n, PLANE(f))));
    END;
}

/* ================================================================ material.h */

static const adem_burgers_params GOODP = {50e6, 5e9, 12e6, 180e6};
static const double T5[5] = {0.1, 1, 2, 5, 10};
static const double E5[5] = {3e-3, 4e-3, 5e-3, 6e-3, 7e-3};

PROBE(p_burgers_creep_analytic)
{
    BEGIN;
    double o[5];
    adem_burgers_params p = GOODP;
    double bt[5] = {0.1, NAN, 2, 5, 10};
    S(K_NULL, adem_burgers_creep_analytic(NULL, &p, 1e5, T5, 5));
    S(K_NULL, adem_burgers_creep_analytic(o, NULL, 1e5, T5, 5));
    S(K_NULL, adem_burgers_creep_analytic(o, &p, 1e5, NULL, 5));
    S(K_ZERO, adem_burgers_creep_analytic(o, &p, 1e5, T5, 0));
    S(K_SIZE, adem_burgers_creep_analytic(o, &p, 1e5, T5, SIZE_MAX));
    S(K_SIZE, adem_burgers_creep_analytic(o, &p, 1e5, T5, OVER));
    S(K_NAN, adem_burgers_creep_analytic(o, &p, NAN, T5, 5));
    S(K_INF, adem_burgers_creep_analytic(o, &p, INFINITY, T5, 5));
    S(K_NAN, adem_burgers_creep_analytic(o, &p, 1e5, bt, 5));
    S(K_NEG, (bt[1] = -1, adem_burgers_creep_analytic(o, &p, 1e5, bt, 5)));
    S(K_ZERO, (p.E1 = 0, adem_burgers_creep_analytic(o, &p, 1e5, T5, 5)));
    S(K_NEG, (p.eta2 = -1, adem_burgers_creep_analytic(o, &p, 1e5, T5, 5)));
    S(K_INF, (p.eta1 = INFINITY, adem_burgers_creep_analytic(o, &p, 1e5, T5, 5)));
    S(K_HUGE, (p.E1 = 1e-10, adem_burgers_creep_analytic(o, &p, 1e300, T5, 5)));
    END;
}
PROBE(p_stress_history_create)
{
    BEGIN;
    adem_stress_history *o = NULL;
    double t[3] = {0, 1, 2}, s[3] = {0, 1, 1};
    S(K_NULL, adem_stress_history_create(NULL, t, s, 3));
    S(K_NULL, adem_stress_history_create(&o, NULL, s, 3));
    S(K_NULL, adem_stress_history_create(&o, t, NULL, 3));
    S(K_ZERO, adem_stress_history_create(&o, t, s, 0));
    S(K_SIZE, adem_stress_history_create(&o, t, s, SIZE_MAX));
    S(K_SIZE, adem_stress_history_create(&o, t, s, OVER));
    S(K_NAN, (t[1] = NAN, adem_stress_history_create(&o, t, s, 3)));
    S(K_INF, (s[2] = INFINITY, adem_stress_history_create(&o, t, s, 3)));
    S(K_NEG, (t[2] = -1, adem_stress_history_create(&o, t, s, 3)));
    S(K_ORDER, (t[0] = t[1] = t[2] = 1, adem_stress_history_create(&o, t, s, 3)));
    END;
}
PROBE(p_stress_history_ramp_hold)
{
    BEGIN;
    adem_stress_history *o = NULL;
    S(K_NULL, adem_stress_history_ramp_hold(NULL, 1e5, 1));
    S(K_NAN, adem_stress_history_ramp_hold(&o, NAN, 1));
    S(K_ZERO, adem_stress_history_ramp_hold(&o, 0, 1));
    S(K_INF, adem_stress_history_ramp_hold(&o, INFINITY, 1));
    S(K_NEG, adem_stress_history_ramp_hold(&o, 1e5, -1));
    S(K_NAN, adem_stress_history_ramp_hold(&o, 1e5, NAN));
    S(K_INF, adem_stress_history_ramp_hold(&o, 1e5, INFINITY));
    END;
}
PROBE(p_stress_history_creep_recovery)
{
    BEGIN;
    adem_stress_history *o = NULL;
    S(K_NULL, adem_stress_history_creep_recovery(NULL, 1e5, 1, 10));
    S(K_NAN, adem_stress_history_creep_recovery(&o, NAN, 1, 10));
    S(K_ZERO, adem_stress_history_creep_recovery(&o, 0, 1, 10));
    S(K_NEG, adem_stress_history_creep_recovery(&o, 1e5, -1, 10));
    S(K_ORDER, adem_stress_history_creep_recovery(&o, 1e5, 5, 1));
    S(K_INF, adem_stress_history_creep_recovery(&o, 1e5, 1, INFINITY));
    S(K_NAN, adem_stress_history_creep_recovery(&o, 1e5, 1, NAN));
    END;
}
PROBE(p_cyclic_load_def_init)
{
    BEGIN;
    NOOP(adem_cyclic_load_def_init(NULL));
    END;
}
PROBE(p_stress_history_cyclic)
{
    BEGIN;
    adem_stress_history *o = NULL;
    adem_cyclic_load_def d, z;
    adem_cyclic_load_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_stress_history_cyclic(NULL, &d));
    S(K_NULL, adem_stress_history_cyclic(&o, NULL));
    S(K_UNINIT, adem_stress_history_cyclic(&o, &z));
    S(K_RANGE, (d.shape = (adem_pulse_shape)5, adem_stress_history_cyclic(&o, &d)));
    S(K_NAN, (d.sigma_peak = NAN, adem_stress_history_cyclic(&o, &d)));
    S(K_INF, (d.sigma_rest = INFINITY, adem_stress_history_cyclic(&o, &d)));
    S(K_ZERO, (d.t_pulse = 0, adem_stress_history_cyclic(&o, &d)));
    S(K_NEG, (d.t_rest = -1, adem_stress_history_cyclic(&o, &d)));
    S(K_ZERO, (d.n_cycles = 0, adem_stress_history_cyclic(&o, &d)));
    S(K_SIZE, (d.n_cycles = SIZE_MAX, adem_stress_history_cyclic(&o, &d)));
    S(K_SIZE, (d.n_cycles = 100000000u, d.n_segments = 100000u, adem_stress_history_cyclic(&o, &d)));
    S(K_ZERO, (d.n_segments = 1, adem_stress_history_cyclic(&o, &d)));
    S(K_HUGE, (d.n_segments = SIZE_MAX, adem_stress_history_cyclic(&o, &d)));
    S(K_NEG, (d.shape = ADEM_PULSE_SQUARE, d.t_edge = -1, adem_stress_history_cyclic(&o, &d)));
    S(K_HUGE, (d.t_pulse = 1e308, d.t_rest = 1e308, d.n_cycles = 10,
               adem_stress_history_cyclic(&o, &d)));
    END;
}
PROBE(p_stress_history_destroy)
{
    BEGIN;
    NOOP(adem_stress_history_destroy(NULL));
    END;
}
PROBE(p_stress_history_count)
{
    BEGIN;
    V(K_NULL, adem_stress_history_count(NULL) == 0);
    END;
}
PROBE(p_stress_history_knots)
{
    BEGIN;
    double t[8], s[8];
    S(K_NULL, adem_stress_history_knots(t, s, 8, NULL));
    S(K_NULL, adem_stress_history_knots(NULL, s, 8, H(f)));
    S(K_ZERO, adem_stress_history_knots(t, s, 0, H(f)));
    S(K_ZERO, adem_stress_history_knots(t, s, 1, H(f)));
    END;
}
PROBE(p_stress_history_eval)
{
    BEGIN;
    double o;
    S(K_NULL, adem_stress_history_eval(&o, NULL, 1));
    S(K_NULL, adem_stress_history_eval(NULL, H(f), 1));
    S(K_NAN, adem_stress_history_eval(&o, H(f), NAN));
    S(K_INF, adem_stress_history_eval(&o, H(f), INFINITY));
    END;
}
PROBE(p_burgers_solver_def_init)
{
    BEGIN;
    NOOP(adem_burgers_solver_def_init(NULL));
    END;
}
PROBE(p_burgers_response)
{
    BEGIN;
    double o[5], sens[20];
    adem_burgers_params p = GOODP;
    adem_burgers_solver_def d, z;
    adem_burgers_solver_def_init(&d);
    memset(&z, 0, sizeof z);
    double bt[5] = {0.1, 1, NAN, 5, 10};
    S(K_NULL, adem_burgers_response(NULL, sens, &p, H(f), T5, 5, NULL));
    S(K_NULL, adem_burgers_response(o, sens, NULL, H(f), T5, 5, NULL));
    S(K_NULL, adem_burgers_response(o, sens, &p, NULL, T5, 5, NULL));
    S(K_NULL, adem_burgers_response(o, sens, &p, H(f), NULL, 5, NULL));
    S(K_UNINIT, adem_burgers_response(o, sens, &p, H(f), T5, 5, &z));
    S(K_ZERO, adem_burgers_response(o, sens, &p, H(f), T5, 0, NULL));
    S(K_SIZE, adem_burgers_response(o, sens, &p, H(f), T5, SIZE_MAX, NULL));
    S(K_SIZE, adem_burgers_response(o, sens, &p, H(f), T5, OVER, NULL));
    S(K_SIZE, adem_burgers_response(o, sens, &p, H(f), T5, SIZE_MAX / 4 + 2, NULL));
    S(K_NAN, adem_burgers_response(o, sens, &p, H(f), bt, 5, NULL));
    S(K_ORDER, (bt[2] = 0.5, adem_burgers_response(o, sens, &p, H(f), bt, 5, NULL)));
    S(K_NEG, (bt[0] = -1, bt[2] = 2, adem_burgers_response(o, sens, &p, H(f), bt, 5, NULL)));
    S(K_ZERO, (p.E2 = 0, adem_burgers_response(o, sens, &p, H(f), T5, 5, NULL)));
    S(K_NAN, (p.eta1 = NAN, adem_burgers_response(o, sens, &p, H(f), T5, 5, NULL)));
    S(K_NEG, (d.rtol = -1, adem_burgers_response(o, sens, &p, H(f), T5, 5, &d)));
    S(K_NEG, (d.atol = -1, adem_burgers_response(o, sens, &p, H(f), T5, 5, &d)));
    S(K_ZERO, (d.max_steps = 0, adem_burgers_response(o, sens, &p, H(f), T5, 5, &d)));
    S(K_INF, adem_burgers_response(o, sens, &p, H(f), (double[2]){0, INFINITY}, 2, NULL));
    END;
}
PROBE(p_burgers_fit_def_init)
{
    BEGIN;
    NOOP(adem_burgers_fit_def_init(NULL));
    END;
}
PROBE(p_burgers_fit)
{
    BEGIN;
    adem_burgers_fit_result r;
    adem_burgers_fit_def d, z;
    adem_burgers_fit_def_init(&d);
    memset(&z, 0, sizeof z);
    double e[5] = {3e-3, 4e-3, NAN, 6e-3, 7e-3};
    S(K_NULL, adem_burgers_fit(NULL, H(f), T5, E5, 5, NULL));
    S(K_NULL, adem_burgers_fit(&r, NULL, T5, E5, 5, NULL));
    S(K_NULL, adem_burgers_fit(&r, H(f), NULL, E5, 5, NULL));
    S(K_NULL, adem_burgers_fit(&r, H(f), T5, NULL, 5, NULL));
    S(K_UNINIT, adem_burgers_fit(&r, H(f), T5, E5, 5, &z));
    S(K_ZERO, adem_burgers_fit(&r, H(f), T5, E5, 0, NULL));
    S(K_RANGE, adem_burgers_fit(&r, H(f), T5, E5, 4, NULL));
    S(K_SIZE, adem_burgers_fit(&r, H(f), T5, E5, SIZE_MAX, NULL));
    S(K_SIZE, adem_burgers_fit(&r, H(f), T5, E5, OVER, NULL));
    S(K_SIZE, adem_burgers_fit(&r, H(f), T5, E5, SIZE_MAX / 16 + 1, NULL));
    S(K_NAN, adem_burgers_fit(&r, H(f), T5, e, 5, NULL));
    S(K_INF, (e[2] = INFINITY, adem_burgers_fit(&r, H(f), T5, e, 5, NULL)));
    S(K_NEG, (d.initial = (adem_burgers_params){-1, 1, 1, 1},
              adem_burgers_fit(&r, H(f), T5, E5, 5, &d)));
    S(K_ZERO, (d.relative_floor = 0, adem_burgers_fit(&r, H(f), T5, E5, 5, &d)));
    S(K_ZERO, (d.max_iter = 0, adem_burgers_fit(&r, H(f), T5, E5, 5, &d)));
    S(K_NAN, (d.xtol = NAN, adem_burgers_fit(&r, H(f), T5, E5, 5, &d)));
    S(K_RANGE, (d.max_condition = 0.5, adem_burgers_fit(&r, H(f), T5, E5, 5, &d)));
    S(K_RANGE, (d.weighting = (adem_fit_weighting)4, adem_burgers_fit(&r, H(f), T5, E5, 5, &d)));
    S(K_UNINIT, (d.solver.version = 0, adem_burgers_fit(&r, H(f), T5, E5, 5, &d)));
    END;
}
PROBE(p_creep_csv_def_init)
{
    BEGIN;
    NOOP(adem_creep_csv_def_init(NULL));
    END;
}
PROBE(p_creep_data_read)
{
    BEGIN;
    adem_creep_data o;
    adem_creep_csv_def d, z;
    adem_creep_csv_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_creep_data_read(NULL, CSV(f), NULL));
    S(K_NULL, adem_creep_data_read(&o, NULL, NULL));
    S(K_UNINIT, adem_creep_data_read(&o, CSV(f), &z));
    S(K_RANGE, adem_creep_data_read(&o, PATH(f, "missing.csv"), NULL));
    S(K_ORDER, adem_creep_data_read(&o, f->dir, NULL)); /* a folder */
    S(K_RANGE, (d.delimiter = 'x', adem_creep_data_read(&o, CSV(f), &d)));
    S(K_NEG, (d.time_column = -1, adem_creep_data_read(&o, CSV(f), &d)));
    S(K_HUGE, (d.strain_column = INT32_MAX, adem_creep_data_read(&o, CSV(f), &d)));
    S(K_RANGE, (d.stress_column = 0, adem_creep_data_read(&o, CSV(f), &d)));
    S(K_RANGE, (d.strain_kind = (adem_creep_column)3, adem_creep_data_read(&o, CSV(f), &d)));
    S(K_ZERO, (d.strain_kind = ADEM_CREEP_DEFORMATION_MM, adem_creep_data_read(&o, CSV(f), &d)));
    S(K_NAN, (d.strain_kind = ADEM_CREEP_DEFORMATION_MM, d.height = NAN,
              adem_creep_data_read(&o, CSV(f), &d)));
    S(K_RANGE, (d.stress_unit = (adem_stress_unit)-1, adem_creep_data_read(&o, CSV(f), &d)));
    S(K_RANGE, (d.stress_column = 9, adem_creep_data_read(&o, CSV(f), &d))); /* a short line */
    END;
}
PROBE(p_creep_data_read_into)
{
    BEGIN;
    double t[4], e[4], s[4];
    size_t n;
    adem_creep_csv_def d, z;
    adem_creep_csv_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_creep_data_read_into(NULL, t, e, NULL, 4, CSV(f), NULL));
    S(K_NULL, adem_creep_data_read_into(&n, NULL, e, NULL, 4, CSV(f), NULL));
    S(K_NULL, adem_creep_data_read_into(&n, t, NULL, NULL, 4, CSV(f), NULL));
    S(K_NULL, adem_creep_data_read_into(&n, t, e, NULL, 4, NULL, NULL));
    S(K_NULL, (d.stress_column = 2, adem_creep_data_read_into(&n, t, e, NULL, 4, CSV(f), &d)));
    S(K_UNINIT, adem_creep_data_read_into(&n, t, e, s, 4, CSV(f), &z));
    S(K_ZERO, adem_creep_data_read_into(&n, t, e, s, 0, CSV(f), NULL));
    S(K_ZERO, adem_creep_data_read_into(&n, t, e, s, 2, CSV(f), NULL));
    S(K_RANGE, adem_creep_data_read_into(&n, t, e, s, 4, PATH(f, "none.csv"), NULL));
    S(K_NEG, (d.strain_column = -3, adem_creep_data_read_into(&n, t, e, s, 4, CSV(f), &d)));
    END;
}
PROBE(p_creep_data_free)
{
    BEGIN;
    NOOP(adem_creep_data_free(NULL));
    END;
}
PROBE(p_creep_data_ramp_get)
{
    BEGIN;
    double t, sg;
    adem_creep_data d;
    memset(&d, 0, sizeof d);
    S(K_NULL, adem_creep_data_ramp_get(NULL, &sg, &d));
    S(K_NULL, adem_creep_data_ramp_get(&t, NULL, &d));
    S(K_NULL, adem_creep_data_ramp_get(&t, &sg, NULL));
    S(K_ZERO, adem_creep_data_ramp_get(&t, &sg, &d)); /* no records */
    END;
}
PROBE(p_creep_data_history_create)
{
    BEGIN;
    adem_stress_history *h = NULL;
    adem_creep_data d;
    memset(&d, 0, sizeof d);
    S(K_NULL, adem_creep_data_history_create(NULL, &d));
    S(K_NULL, adem_creep_data_history_create(&h, NULL));
    S(K_ZERO, adem_creep_data_history_create(&h, &d)); /* no records */
    END;
}
PROBE(p_burgers_micro_from_macro)
{
    BEGIN;
    adem_burgers_micro o;
    adem_burgers_params p = GOODP;
    S(K_NULL, adem_burgers_micro_from_macro(NULL, &p, 2e-3, 0.35));
    S(K_NULL, adem_burgers_micro_from_macro(&o, NULL, 2e-3, 0.35));
    S(K_ZERO, adem_burgers_micro_from_macro(&o, &p, 0, 0.35));
    S(K_NEG, adem_burgers_micro_from_macro(&o, &p, -2e-3, 0.35));
    S(K_NAN, adem_burgers_micro_from_macro(&o, &p, NAN, 0.35));
    S(K_INF, adem_burgers_micro_from_macro(&o, &p, INFINITY, 0.35));
    S(K_RANGE, adem_burgers_micro_from_macro(&o, &p, 2e-3, 0.5));
    S(K_RANGE, adem_burgers_micro_from_macro(&o, &p, 2e-3, -1));
    S(K_NAN, adem_burgers_micro_from_macro(&o, &p, 2e-3, NAN));
    S(K_ZERO, (p.E1 = 0, adem_burgers_micro_from_macro(&o, &p, 2e-3, 0.35)));
    S(K_INF, (p.eta2 = INFINITY, adem_burgers_micro_from_macro(&o, &p, 2e-3, 0.35)));
    S(K_HUGE, (p.E1 = 1e300, adem_burgers_micro_from_macro(&o, &p, 1e300, 0.35)));
    END;
}
PROBE(p_burgers_micro_mastic_aggregate)
{
    BEGIN;
    adem_burgers_micro o, m = {1e5, 1e7, 2e4, 3e5, 4e4, 4e6, 8e3, 1e5};
    S(K_NULL, adem_burgers_micro_mastic_aggregate(NULL, &m, 1e6, 1e6));
    S(K_NULL, adem_burgers_micro_mastic_aggregate(&o, NULL, 1e6, 1e6));
    S(K_ZERO, adem_burgers_micro_mastic_aggregate(&o, &m, 0, 1e6));
    S(K_NEG, adem_burgers_micro_mastic_aggregate(&o, &m, 1e6, -1));
    S(K_NAN, adem_burgers_micro_mastic_aggregate(&o, &m, NAN, 1e6));
    S(K_NAN, (m.C_ks = NAN, adem_burgers_micro_mastic_aggregate(&o, &m, 1e6, 1e6)));
    S(K_ZERO, (m.K_mn = 0, adem_burgers_micro_mastic_aggregate(&o, &m, 1e6, 1e6)));
    S(K_INF, (m.K_ms = INFINITY, adem_burgers_micro_mastic_aggregate(&o, &m, 1e6, 1e6)));
    END;
}

/* ================================================================ experiment.h */

PROBE(p_servo_def_init)
{
    BEGIN;
    NOOP(adem_servo_def_init(NULL));
    END;
}
PROBE(p_fixture_servo_create)
{
    BEGIN;
    adem_fixture *o = NULL;
    adem_servo_def d, z;
    adem_servo_def_init(&d);
    memset(&z, 0, sizeof z);
    d.area = 0.01, d.contact_stiffness = 1e5, d.material = 1;
    S(K_NULL, adem_fixture_servo_create(NULL, W(f), &d));
    S(K_NULL, adem_fixture_servo_create(&o, NULL, &d));
    S(K_NULL, adem_fixture_servo_create(&o, W(f), NULL));
    S(K_UNINIT, adem_fixture_servo_create(&o, W(f), &z));
    S(K_RANGE, (d.mode = (adem_servo_mode)4, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_NAN, (d.target = NAN, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_ZERO, (d.area = 0, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_NEG, (d.gain = -1, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_ZERO, (d.contact_stiffness = 0, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_ZERO, (d.relax = 0, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_RANGE, (d.relax = 2, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_NEG, (d.max_velocity = -1, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_ZERO, (d.interval = 0, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_NEG, (d.ramp_time = -1, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_NAN, (d.integral_time = NAN, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_INF, (d.point[0] = INFINITY, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_ZERO, (d.normal[2] = 0, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_RANGE, (d.material = 9, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_NEG, (d.half_extent[0] = -1, adem_fixture_servo_create(&o, W(f), &d)));
    S(K_INF, (d.target = INFINITY, adem_fixture_servo_create(&o, W(f), &d)));
    END;
}
PROBE(p_fixture_servo_destroy)
{
    BEGIN;
    NOOP(adem_fixture_servo_destroy(NULL));
    NOOP(adem_fixture_servo_destroy(PLANE(f)));
    END;
}
PROBE(p_fixture_servo_stress)
{
    BEGIN;
    double o;
    S(K_NULL, adem_fixture_servo_stress(NULL, &o));
    S(K_NULL, adem_fixture_servo_stress(SERVO(f), NULL));
    S(K_ORDER, adem_fixture_servo_stress(PLANE(f), &o));
    S(K_ORDER, adem_fixture_servo_stress(SERVO_F(f), &o));
    END;
}
PROBE(p_fixture_servo_force)
{
    BEGIN;
    double o;
    S(K_NULL, adem_fixture_servo_force(NULL, &o));
    S(K_NULL, adem_fixture_servo_force(SERVO(f), NULL));
    S(K_ORDER, adem_fixture_servo_force(USER(f), &o));
    END;
}
PROBE(p_fixture_servo_target)
{
    BEGIN;
    double o;
    S(K_NULL, adem_fixture_servo_target(NULL, &o));
    S(K_NULL, adem_fixture_servo_target(SERVO(f), NULL));
    S(K_ORDER, adem_fixture_servo_target(CYL(f), &o));
    END;
}
PROBE(p_fixture_servo_set_target)
{
    BEGIN;
    S(K_NULL, adem_fixture_servo_set_target(NULL, 1));
    S(K_NAN, adem_fixture_servo_set_target(SERVO(f), NAN));
    S(K_INF, adem_fixture_servo_set_target(SERVO(f), -INFINITY));
    S(K_ORDER, adem_fixture_servo_set_target(PLANE(f), 1));
    END;
}
PROBE(p_fixture_servo_position)
{
    BEGIN;
    double o[3];
    S(K_NULL, adem_fixture_servo_position(NULL, o));
    S(K_NULL, adem_fixture_servo_position(SERVO(f), NULL));
    S(K_ORDER, adem_fixture_servo_position(BOX(f), o));
    END;
}
PROBE(p_fixture_servo_displacement)
{
    BEGIN;
    double o;
    S(K_NULL, adem_fixture_servo_displacement(NULL, &o));
    S(K_NULL, adem_fixture_servo_displacement(SERVO(f), NULL));
    S(K_ORDER, adem_fixture_servo_displacement(PLANE(f), &o));
    END;
}
PROBE(p_fixture_servo_wall)
{
    BEGIN;
    adem_fixture *o;
    S(K_NULL, adem_fixture_servo_wall(NULL, &o));
    S(K_NULL, adem_fixture_servo_wall(SERVO(f), NULL));
    S(K_ORDER, adem_fixture_servo_wall(PLANE(f), &o));
    END;
}
PROBE(p_creep_test_def_init)
{
    BEGIN;
    NOOP(adem_creep_test_def_init(NULL));
    END;
}
PROBE(p_creep_result_free)
{
    BEGIN;
    NOOP(adem_creep_result_free(NULL));
    END;
}
PROBE(p_creep_calibration_free)
{
    BEGIN;
    NOOP(adem_creep_calibration_free(NULL));
    END;
}
/* which: 0 adem_creep_test_run, 1 _calibrate, 2 _elastic_run, 3 _micro_predict (the same
 * def checks) */
static int creep_cases(fx *f, int i, int *count, const char **what, int *cls, int *mode,
                       int which)
{
    BEGIN;
    adem_creep_result r;
    adem_creep_calibration c;
    adem_creep_elastic_result e;
    adem_burgers_micro m;
    adem_creep_calibration k;
    memset(&k, 0, sizeof k);
    k.micro_bulk = (adem_burgers_micro){1e5, 1e7, 2.4e4, 3.6e5, 3.7e4, 3.7e6, 8.9e3, 1.3e5};
    k.ball_radius = 1e-3, k.lambda = 1000, k.height = 0.1;
    adem_creep_test_def d, z;
    adem_creep_test_def_init(&d);
    memset(&z, 0, sizeof z);
    double ot[3] = {1, 2, 3};
#define RUN(dd)                                                                                    \
    (which == 1   ? adem_creep_test_calibrate(&c, dd, NULL, NULL)                                  \
     : which == 2 ? adem_creep_test_elastic_run(&e, dd, NULL, NULL)                                \
     : which == 3 ? adem_creep_test_micro_predict(&m, NULL, NULL, dd, &k, NULL, NULL)              \
                  : adem_creep_test_run(&r, dd, NULL, NULL))
    S(K_NULL, which == 1   ? adem_creep_test_calibrate(NULL, &d, NULL, NULL)
              : which == 2 ? adem_creep_test_elastic_run(NULL, &d, NULL, NULL)
              : which == 3 ? adem_creep_test_micro_predict(NULL, NULL, NULL, &d, &k, NULL, NULL)
                           : adem_creep_test_run(NULL, &d, NULL, NULL));
    S(K_NULL, RUN(NULL));
    if (which == 3) {
#define PRED(setup) (setup, adem_creep_test_micro_predict(&m, NULL, NULL, &d, &k, NULL, NULL))
        S(K_NULL, adem_creep_test_micro_predict(&m, NULL, NULL, &d, NULL, NULL, NULL));
        S(K_ZERO, PRED(k.ball_radius = 0));
        S(K_NAN, PRED(k.height = NAN));
        S(K_INF, PRED(k.ball_radius = INFINITY));
        S(K_RANGE, PRED(k.lambda = 0.5));
        S(K_NAN, PRED(k.lambda = NAN));
        S(K_NEG, PRED(k.micro_bulk.K_ms = -1));
        S(K_ZERO, PRED(k.micro_bulk.K_mn = 0));
        S(K_NAN, PRED(k.micro_bulk.C_kn = NAN));
        S(K_HUGE, PRED((k.micro_bulk.K_mn = 1e300, k.ball_radius = 1e-300)));
#undef PRED
    }
    S(K_UNINIT, RUN(&z));
    S(K_UNINIT, (d.version = ADEM_DEF_VERSION, RUN(&d)));
    S(K_ZERO, (d.ball_radius = 0, RUN(&d)));
    S(K_NAN, (d.diameter = NAN, RUN(&d)));
    S(K_RANGE, (d.diameter = 3e-3, RUN(&d)));
    S(K_HUGE, (d.height = 1e6, RUN(&d)));
    S(K_HUGE, (d.ball_radius = 1e-6, RUN(&d)));
    S(K_HUGE, (d.diameter = 1e300, d.height = 1e300, RUN(&d)));
    S(K_NEG, (d.density = -1, RUN(&d)));
    S(K_ZERO, (d.stress = 0, RUN(&d)));
    S(K_INF, (d.duration = INFINITY, RUN(&d)));
    S(K_ZERO, (d.macro.E1 = 0, RUN(&d)));
    S(K_RANGE, (d.nu = 0.5, RUN(&d)));
    S(K_NEG, (d.micro.K_mn = -1, d.micro.C_mn = 1, RUN(&d)));
    S(K_RANGE, (d.wall_model = (adem_creep_wall_model)3, RUN(&d)));
    S(K_RANGE, (d.ramp_time = d.duration, RUN(&d)));
    S(K_RANGE, (d.lambda = 0.5, RUN(&d)));
    S(K_NEG, (d.dt = -1, RUN(&d)));
    S(K_ZERO, (d.safety = 0, RUN(&d)));
    S(K_RANGE, (d.local_damping = 1, RUN(&d)));
    S(K_NEG, (d.bond_gap = -1, RUN(&d)));
    S(K_ZERO, (d.n_output = 1, RUN(&d)));
    S(K_SIZE, (d.n_output = OVER, RUN(&d)));
    S(K_SIZE, (d.n_output = 1000000000u, RUN(&d)));
    S(K_SIZE, (d.n_output = SIZE_MAX, d.output_times = ot, RUN(&d)));
    S(K_ORDER, (ot[1] = 0.5, d.output_times = ot, d.n_output = 3, RUN(&d)));
    S(K_NAN, (ot[2] = NAN, d.output_times = ot, d.n_output = 3, RUN(&d)));
    S(K_RANGE, (d.error_from = 1e9, RUN(&d)));
    S(K_NEG, (d.threads = -1, RUN(&d)));
    S(K_RANGE, (d.correction = (adem_creep_correction)7, RUN(&d)));
    S(K_NEG, (d.fit_iterations = -1, RUN(&d)));
#undef RUN
    END;
}
PROBE(p_creep_test_run) { return creep_cases(f, i, count, what, cls, mode, 0); }
PROBE(p_creep_test_calibrate) { return creep_cases(f, i, count, what, cls, mode, 1); }
PROBE(p_creep_test_elastic_run) { return creep_cases(f, i, count, what, cls, mode, 2); }
PROBE(p_creep_test_micro_predict) { return creep_cases(f, i, count, what, cls, mode, 3); }

/* ================================================================ io.h */

PROBE(p_io_checkpoint_write)
{
    BEGIN;
    const double x[2] = {1, 2};
    adem_io_extra e[2] = {{"a", x, 2}, {"b", x, 2}};
    S(K_NULL, adem_io_checkpoint_write(NULL, W(f), IT(f), NULL, 0));
    S(K_NULL, adem_io_checkpoint_write(PATH(f, "c.h5"), NULL, IT(f), NULL, 0));
    S(K_NULL, adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), NULL, NULL, 0));
    S(K_NULL, adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), IT(f), NULL, 1));
    S(K_SIZE, adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), IT(f), e, SIZE_MAX));
    S(K_NULL, (e[0].name = NULL, adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), IT(f), e, 2)));
    S(K_RANGE, (e[0].name = "a/b", adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), IT(f), e, 2)));
    S(K_ZERO, (e[0].name = "", adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), IT(f), e, 2)));
    S(K_HUGE, (e[0].name = "a123456789012345678901234567890123456789012345678901234567890123",
               adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), IT(f), e, 2)));
    S(K_ORDER, (e[1].name = "a", adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), IT(f), e, 2)));
    S(K_NULL, (e[1].data = NULL, adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), IT(f), e, 2)));
    S(K_SIZE, (e[1].n = SIZE_MAX, adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), IT(f), e, 2)));
    S(K_SIZE, (e[1].n = OVER, adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), IT(f), e, 2)));
    S(K_ZERO, adem_io_checkpoint_write("", W(f), IT(f), NULL, 0));
    S(K_RANGE, adem_io_checkpoint_write(PATH(f, "no/such/dir/c.h5"), W(f), IT(f), NULL, 0));
    S(K_ORDER, adem_io_checkpoint_write(PATH(f, "c.h5"), W(f), UNSTABLE(f), NULL, 0));
    END;
}
/* a world of another make-up (one ball) and its integrator */
static adem_world *OTHER_W(fx *f, adem_integrator **it)
{
    if (!f->ow) {
        adem_world_def wd;
        adem_world_def_init(&wd);
        MUST(adem_world_create(&f->ow, &wd));
        adem_material_def md;
        adem_material_def_init(&md);
        MUST(adem_world_add_material(f->ow, &md, NULL));
        MUST(adem_world_add_ball(f->ow, 0, ONE3, 0.01, NULL));
        adem_integrator_def id;
        adem_integrator_def_init(&id);
        MUST(adem_integrator_create(&f->oit, f->ow, &id));
    }
    *it = f->oit;
    return f->ow;
}
PROBE(p_io_checkpoint_restore)
{
    BEGIN;
    adem_integrator *oi = NULL;
    S(K_NULL, adem_io_checkpoint_restore(NULL, IT(f), CKPT(f)));
    S(K_NULL, adem_io_checkpoint_restore(W(f), NULL, CKPT(f)));
    S(K_NULL, adem_io_checkpoint_restore(W(f), IT(f), NULL));
    S(K_RANGE, adem_io_checkpoint_restore(W(f), IT(f), PATH(f, "missing.h5")));
    S(K_RANGE, adem_io_checkpoint_restore(W(f), IT(f), JUNK(f)));
    S(K_ORDER, adem_io_checkpoint_restore(W(f), IT(f), SPFILE(f)));
    S(K_ORDER, (CKPT(f), OTHER_W(f, &oi), adem_io_checkpoint_restore(W(f), oi, f->ckpt)));
    S(K_ORDER, (CKPT(f), adem_io_checkpoint_restore(OTHER_W(f, &oi), oi, f->ckpt)));
    END;
}
PROBE(p_io_checkpoint_extra_get)
{
    BEGIN;
    double o[2];
    size_t n;
    S(K_NULL, adem_io_checkpoint_extra_get(o, 2, NULL, CKPT(f), "servo"));
    S(K_NULL, adem_io_checkpoint_extra_get(o, 2, &n, NULL, "servo"));
    S(K_NULL, adem_io_checkpoint_extra_get(o, 2, &n, CKPT(f), NULL));
    S(K_RANGE, adem_io_checkpoint_extra_get(o, 2, &n, CKPT(f), "nothing"));
    S(K_ZERO, adem_io_checkpoint_extra_get(o, 1, &n, CKPT(f), "servo"));
    S(K_ZERO, adem_io_checkpoint_extra_get(o, 0, &n, CKPT(f), "servo"));
    S(K_RANGE, adem_io_checkpoint_extra_get(o, 2, &n, CKPT(f), "../world"));
    S(K_RANGE, adem_io_checkpoint_extra_get(o, 2, &n, JUNK(f), "servo"));
    S(K_RANGE, adem_io_checkpoint_extra_get(o, 2, &n, PATH(f, "none.h5"), "servo"));
    END;
}
PROBE(p_snapshot_def_init)
{
    BEGIN;
    NOOP(adem_snapshot_def_init(NULL));
    END;
}
PROBE(p_snapshot_create)
{
    BEGIN;
    adem_snapshot *o = NULL;
    adem_snapshot_def d, z;
    adem_snapshot_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_snapshot_create(NULL, PATH(f, "s.h5"), &d));
    S(K_NULL, adem_snapshot_create(&o, NULL, &d));
    S(K_NULL, adem_snapshot_create(&o, PATH(f, "s.h5"), NULL));
    S(K_UNINIT, adem_snapshot_create(&o, PATH(f, "s.h5"), &z));
    S(K_ZERO, adem_snapshot_create(&o, "", &d));
    S(K_RANGE, (d.deflate = 10, adem_snapshot_create(&o, PATH(f, "s.h5"), &d)));
    S(K_NEG, (d.deflate = -1, adem_snapshot_create(&o, PATH(f, "s.h5"), &d)));
    S(K_RANGE, (d.one_file_per_step = 2, adem_snapshot_create(&o, PATH(f, "s.h5"), &d)));
    S(K_NEG, (d.contacts = -1, adem_snapshot_create(&o, PATH(f, "s.h5"), &d)));
    S(K_RANGE, adem_snapshot_create(&o, PATH(f, "no/dir/s.h5"), &d));
    END;
}
PROBE(p_snapshot_fixture_add)
{
    BEGIN;
    S(K_NULL, adem_snapshot_fixture_add(NULL, PLANE(f), "floor"));
    S(K_NULL, adem_snapshot_fixture_add(SNAP(f), NULL, "floor"));
    S(K_NULL, adem_snapshot_fixture_add(SNAP(f), PLANE(f), NULL));
    S(K_ZERO, adem_snapshot_fixture_add(SNAP(f), PLANE(f), ""));
    S(K_RANGE, adem_snapshot_fixture_add(SNAP(f), PLANE(f), "a/b"));
    S(K_RANGE, adem_snapshot_fixture_add(SNAP(f), PLANE(f), "a b"));
    S(K_HUGE, adem_snapshot_fixture_add(
                  SNAP(f), PLANE(f), "a123456789012345678901234567890123456789012345678901234567890123"));
    S(K_ORDER, (adem_snapshot_fixture_add(SNAP(f), PLANE(f), "floor"),
                adem_snapshot_fixture_add(SNAP(f), BOX(f), "floor")));
    S(K_ORDER, adem_snapshot_fixture_add(SNAP(f), USER(f), "user"));
    END;
}
PROBE(p_snapshot_write)
{
    BEGIN;
    adem_integrator *oi;
    S(K_NULL, adem_snapshot_write(NULL, W(f), 0));
    S(K_NULL, adem_snapshot_write(SNAP(f), NULL, 0));
    S(K_NAN, adem_snapshot_write(SNAP(f), W(f), NAN));
    S(K_INF, adem_snapshot_write(SNAP(f), W(f), INFINITY));
    S(K_ORDER, (adem_snapshot_fixture_add(SNAP(f), PLANE(f), "floor"),
                adem_snapshot_write(SNAP(f), OTHER_W(f, &oi), 0)));
    END;
}
PROBE(p_snapshot_step_count)
{
    BEGIN;
    V(K_NULL, adem_snapshot_step_count(NULL) == 0);
    END;
}
PROBE(p_snapshot_close)
{
    BEGIN;
    NOOP(adem_snapshot_close(NULL));
    END;
}

/* ================================================================ specimen.h */

PROBE(p_specimen_def_init)
{
    BEGIN;
    NOOP(adem_specimen_def_init(NULL));
    END;
}
PROBE(p_specimen_generate)
{
    BEGIN;
    adem_specimen *o = NULL;
    adem_specimen_def d, z;
    adem_specimen_def_init(&d);
    memset(&z, 0, sizeof z);
#define GEN(set) (set, adem_specimen_generate(&o, &d))
    S(K_NULL, adem_specimen_generate(NULL, &d));
    S(K_NULL, adem_specimen_generate(&o, NULL));
    S(K_UNINIT, adem_specimen_generate(&o, &z));
    S(K_RANGE, GEN(d.n_sieves = 1));
    S(K_RANGE, GEN(d.n_sieves = ADEM_SPECIMEN_MAX_SIEVES + 1));
    S(K_NAN, GEN(d.sieve_size[3] = NAN));
    S(K_ORDER, GEN(d.sieve_size[3] = 0.02));
    S(K_RANGE, GEN(d.passing_pct[2] = 120));
    S(K_NEG, GEN(d.passing_pct[9] = -1));
    S(K_RANGE, GEN(d.coarse_limit = 2.5e-3));
    S(K_RANGE, GEN(d.size_distribution = (adem_size_dist)9));
    S(K_NEG, GEN(d.asphalt_content_pct = -1));
    S(K_ZERO, GEN(d.aggregate_density = 0));
    S(K_INF, GEN(d.binder_density = INFINITY));
    S(K_NEG, GEN(d.mastic_density = -1));
    S(K_RANGE, GEN(d.air_voids_pct = 100));
    S(K_RANGE, GEN(d.coarse_fraction = 0.9));
    S(K_RANGE, GEN(d.mould = (adem_mould_type)9));
    S(K_NEG, GEN(d.mould_size[0] = -1));
    S(K_ZERO, GEN(d.mould = ADEM_MOULD_BOX));
    S(K_HUGE, GEN((d.mould = ADEM_MOULD_BOX, d.mould_size[0] = d.mould_size[1] = d.mould_size[2] = 1e3)));
    S(K_HUGE, GEN((d.mould = ADEM_MOULD_BOX, d.mould_size[0] = d.mould_size[1] = d.mould_size[2] = 1e300)));
    S(K_RANGE, GEN(d.shape_points = 7));
    S(K_HUGE, GEN(d.shape_points = INT32_MAX));
    S(K_ZERO, GEN(d.elongation_mean = 0));
    S(K_NEG, GEN(d.elongation_sd = -1));
    S(K_NAN, GEN(d.flatness_min = NAN));
    S(K_RANGE, GEN(d.pebble_grid = 5));
    S(K_ZERO, GEN(d.pebble_max = 0));
    S(K_ZERO, GEN(d.pebble_min_ratio = 0));
    S(K_RANGE, GEN(d.pebble_volume_tol = 1));
    S(K_RANGE, GEN(d.pebble_fit = (adem_pebble_fit)5));
    S(K_RANGE, GEN(d.packing = (adem_packing_mode)7));
    S(K_ZERO, GEN(d.placement_attempts = 0));
    S(K_NEG, GEN(d.aggregate_gap = -1));
    S(K_RANGE, GEN(d.loose_height_factor = 0.5));
    S(K_RANGE, GEN(d.fill_mastic = 2));
    S(K_ZERO, GEN(d.mastic_radius = 0));
    S(K_NAN, GEN(d.mastic_radius = NAN));
    S(K_HUGE, GEN(d.mastic_radius = 1e-6));
    S(K_RANGE, GEN(d.lattice = (adem_lattice)3));
    S(K_RANGE, GEN(d.mastic_overlap_ratio = 1));
    S(K_RANGE, GEN(d.mastic_relocate = -1));
    S(K_RANGE, GEN(d.bond_gap_ratio = 1));
    S(K_NEG, GEN(d.threads = -1));
    S(K_HUGE, GEN(d.threads = 2147483647)); /* (an OpenMP team of 2^31 - 1: fuzz, round 3) */
    S(K_ZERO, GEN(d.clump_resolution = 0));
#undef GEN
    END;
}
PROBE(p_specimen_destroy)
{
    BEGIN;
    NOOP(adem_specimen_destroy(NULL));
    END;
}
PROBE(p_specimen_get_def)
{
    BEGIN;
    adem_specimen_def d;
    S(K_NULL, adem_specimen_get_def(NULL, &d));
    S(K_NULL, adem_specimen_get_def(SP(f), NULL));
    END;
}
PROBE(p_specimen_connectivity_get)
{
    BEGIN;
    adem_specimen_connectivity c;
    S(K_NULL, adem_specimen_connectivity_get(NULL, SP(f)));
    S(K_NULL, adem_specimen_connectivity_get(&c, NULL));
    END;
}
PROBE(p_specimen_aperture_compute)
{
    BEGIN;
    double a, dir[3], cube[24];
    for (int k = 0; k < 8; ++k)
        cube[3 * k] = k & 1, cube[3 * k + 1] = (k >> 1) & 1, cube[3 * k + 2] = (k >> 2) & 1;
    S(K_NULL, adem_specimen_aperture_compute(NULL, dir, cube, 8));
    S(K_NULL, adem_specimen_aperture_compute(&a, dir, NULL, 8));
    S(K_ZERO, adem_specimen_aperture_compute(&a, dir, cube, 0));
    S(K_SIZE, adem_specimen_aperture_compute(&a, dir, cube, OVER));
    S(K_NAN, (cube[4] = NAN, adem_specimen_aperture_compute(&a, dir, cube, 8)));
    S(K_INF, (cube[4] = INFINITY, adem_specimen_aperture_compute(&a, dir, cube, 8)));
    END;
}
PROBE(p_specimen_is_loose)
{
    BEGIN;
    V(K_NULL, adem_specimen_is_loose(NULL) == 0);
    END;
}
PROBE(p_specimen_bounds)
{
    BEGIN;
    double lo[3], hi[3];
    S(K_NULL, adem_specimen_bounds(NULL, lo, hi));
    S(K_NULL, adem_specimen_bounds(SP(f), NULL, hi));
    S(K_NULL, adem_specimen_bounds(SP(f), lo, NULL));
    END;
}
PROBE(p_specimen_stats_get)
{
    BEGIN;
    adem_specimen_stats s;
    S(K_NULL, adem_specimen_stats_get(NULL, &s));
    S(K_NULL, adem_specimen_stats_get(SP(f), NULL));
    END;
}
PROBE(p_specimen_aggregate_count)
{
    BEGIN;
    V(K_NULL, adem_specimen_aggregate_count(NULL) == 0);
    END;
}
PROBE(p_specimen_pebble_count)
{
    BEGIN;
    V(K_NULL, adem_specimen_pebble_count(NULL) == 0);
    END;
}
PROBE(p_specimen_mastic_count)
{
    BEGIN;
    V(K_NULL, adem_specimen_mastic_count(NULL) == 0);
    END;
}
PROBE(p_specimen_bond_count)
{
    BEGIN;
    V(K_NULL, adem_specimen_bond_count(NULL) == 0);
    END;
}
PROBE(p_specimen_mastic_radius)
{
    BEGIN;
    V(K_NULL, adem_specimen_mastic_radius(NULL) == 0.0);
    END;
}
PROBE(p_specimen_get_aggregate)
{
    BEGIN;
    adem_aggregate_info a;
    S(K_NULL, adem_specimen_get_aggregate(NULL, 0, &a));
    S(K_NULL, adem_specimen_get_aggregate(SP(f), 0, NULL));
    S(K_RANGE, adem_specimen_get_aggregate(SP(f), -1, &a));
    S(K_RANGE, adem_specimen_get_aggregate(SP(f), adem_specimen_aggregate_count(SP(f)), &a));
    S(K_RANGE, adem_specimen_get_aggregate(SP(f), INT64_MAX, &a));
    END;
}
PROBE(p_specimen_get_aggregate_shape)
{
    BEGIN;
    double v[3];
    int32_t fc[3];
    S(K_NULL, adem_specimen_get_aggregate_shape(NULL, 0, v, 3, fc, 3));
    S(K_RANGE, adem_specimen_get_aggregate_shape(SP(f), -1, v, 3, fc, 3));
    S(K_RANGE, adem_specimen_get_aggregate_shape(SP(f), INT64_MAX, v, 3, fc, 3));
    S(K_ZERO, adem_specimen_get_aggregate_shape(SP(f), 0, v, 3, NULL, 0));
    S(K_ZERO, adem_specimen_get_aggregate_shape(SP(f), 0, NULL, 0, fc, 3));
    END;
}
PROBE(p_specimen_get_pebbles)
{
    BEGIN;
    double p[3], r[1];
    int64_t a[1];
    size_t n;
    S(K_NULL, adem_specimen_get_pebbles(NULL, p, r, a, 1, &n));
    S(K_ZERO, adem_specimen_get_pebbles(SP(f), p, r, a, 0, &n));
    S(K_ZERO, adem_specimen_get_pebbles(SP(f), p, r, a, 1, &n));
    END;
}
PROBE(p_specimen_get_pebble_offsets)
{
    BEGIN;
    int64_t o[2];
    S(K_NULL, adem_specimen_get_pebble_offsets(NULL, o, 2));
    S(K_NULL, adem_specimen_get_pebble_offsets(SP(f), NULL, 2));
    S(K_ZERO, adem_specimen_get_pebble_offsets(SP(f), o, 0));
    S(K_ZERO, adem_specimen_get_pebble_offsets(SP(f), o, 2));
    END;
}
PROBE(p_specimen_get_mastic)
{
    BEGIN;
    double p[3];
    size_t n;
    S(K_NULL, adem_specimen_get_mastic(NULL, p, 1, &n));
    S(K_ZERO, adem_specimen_get_mastic(SP(f), p, 0, &n));
    S(K_ZERO, adem_specimen_get_mastic(SP(f), p, 1, &n));
    END;
}
PROBE(p_specimen_get_bonds)
{
    BEGIN;
    int64_t b[2];
    int32_t p[2], t[1];
    size_t n;
    S(K_NULL, adem_specimen_get_bonds(NULL, b, p, t, 1, &n));
    S(K_ZERO, adem_specimen_get_bonds(SP(f), b, p, t, 0, &n));
    S(K_ZERO, adem_specimen_get_bonds(SP(f), b, p, t, 1, &n));
    END;
}
PROBE(p_specimen_add_to_world)
{
    BEGIN;
    int64_t id;
    S(K_NULL, adem_specimen_add_to_world(NULL, W(f), 0, 0, &id));
    S(K_NULL, adem_specimen_add_to_world(SP(f), NULL, 0, 0, &id));
    S(K_RANGE, adem_specimen_add_to_world(SP(f), W(f), 2, 0, &id));
    S(K_RANGE, adem_specimen_add_to_world(SP(f), W(f), 0, -1, &id));
    END;
}
PROBE(p_specimen_get_world_ids)
{
    BEGIN;
    int64_t o[4];
    S(K_NULL, adem_specimen_get_world_ids(NULL, 0, 1, o, 4));
    S(K_ORDER, adem_specimen_get_world_ids(SP(f), 0, 1, o, 4)); /* never added */
    S(K_NULL, (adem_specimen_add_to_world(SP(f), W(f), 0, 0, NULL),
               adem_specimen_get_world_ids(SP(f), 0, 1, NULL, 4)));
    S(K_NEG, (adem_specimen_add_to_world(SP(f), W(f), 0, 0, NULL),
              adem_specimen_get_world_ids(SP(f), -1, 1, o, 4)));
    S(K_RANGE, (adem_specimen_add_to_world(SP(f), W(f), 0, 0, NULL),
                adem_specimen_get_world_ids(SP(f), 0, INT64_MAX, o, 4)));
    S(K_RANGE, (adem_specimen_add_to_world(SP(f), W(f), 0, 0, NULL),
                adem_specimen_get_world_ids(SP(f), INT64_MAX, 2, o, 4)));
    S(K_NEG, (adem_specimen_add_to_world(SP(f), W(f), 0, 0, NULL),
              adem_specimen_get_world_ids(SP(f), 0, -4, o, 4)));
    S(K_ZERO, (adem_specimen_add_to_world(SP(f), W(f), 0, 0, NULL),
               adem_specimen_get_world_ids(SP(f), 0, 4, o, 3)));
    END;
}
PROBE(p_compact_def_init)
{
    BEGIN;
    NOOP(adem_compact_def_init(NULL));
    END;
}
PROBE(p_specimen_compact)
{
    BEGIN;
    adem_compact_def d, z;
    adem_compact_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_specimen_compact(NULL, &d));
    S(K_NULL, adem_specimen_compact(SP(f), NULL));
    S(K_UNINIT, adem_specimen_compact(SP(f), &z));
    S(K_NAN, (d.gravity = NAN, adem_specimen_compact(SP(f), &d)));
    S(K_ZERO, (d.kn = 0, adem_specimen_compact(SP(f), &d)));
    S(K_NEG, (d.ks_ratio = -1, adem_specimen_compact(SP(f), &d)));
    S(K_NEG, (d.friction = -1, adem_specimen_compact(SP(f), &d)));
    S(K_INF, (d.wall_friction = INFINITY, adem_specimen_compact(SP(f), &d)));
    S(K_RANGE, (d.local_damping = 1, adem_specimen_compact(SP(f), &d)));
    S(K_ZERO, (d.platen_speed = 0, adem_specimen_compact(SP(f), &d)));
    S(K_ZERO, (d.max_steps = 0, adem_specimen_compact(SP(f), &d)));
    S(K_NEG, (d.settle_steps = -1, adem_specimen_compact(SP(f), &d)));
    S(K_NEG, (d.settle_speed = -1, adem_specimen_compact(SP(f), &d)));
    S(K_RANGE, (d.density_scaling = 2, adem_specimen_compact(SP(f), &d)));
    S(K_NEG, (d.dt = -1, adem_specimen_compact(SP(f), &d)));
    S(K_NEG, (d.threads = -1, adem_specimen_compact(SP(f), &d)));
    S(K_HUGE, (d.threads = 2147483647, adem_specimen_compact(SP(f), &d)));
    END;
}
PROBE(p_specimen_section)
{
    BEGIN;
    adem_specimen *o = NULL;
    const double p[3] = {0.015, 0.015, 0.015}, n[3] = {0, 1, 0};
    S(K_NULL, adem_specimen_section(NULL, SP(f), p, n, 0.004));
    S(K_NULL, adem_specimen_section(&o, NULL, p, n, 0.004));
    S(K_NULL, adem_specimen_section(&o, SP(f), NULL, n, 0.004));
    S(K_NULL, adem_specimen_section(&o, SP(f), p, NULL, 0.004));
    S(K_NAN, adem_specimen_section(&o, SP(f), NAN3, n, 0.004));
    S(K_ZERO, adem_specimen_section(&o, SP(f), p, ZERO3, 0.004));
    S(K_INF, adem_specimen_section(&o, SP(f), p, INF3, 0.004));
    S(K_NEG, adem_specimen_section(&o, SP(f), p, n, -1));
    S(K_NAN, adem_specimen_section(&o, SP(f), p, n, NAN));
    S(K_INF, adem_specimen_section(&o, SP(f), p, n, INFINITY));
    S(K_HUGE, adem_specimen_section(&o, SP(f), (double[3]){0, 1e300, 0}, n, 0.004));
    S(K_RANGE, adem_specimen_section(&o, SP(f), (double[3]){0, 5, 0}, n, 0.004));
    S(K_ZERO, adem_specimen_section(&o, SP(f), p, (double[3]){0, 1e-300, 0}, 0.004));
    END;
}
PROBE(p_specimen_section_info)
{
    BEGIN;
    adem_section_info s;
    S(K_NULL, adem_specimen_section_info(NULL, &s));
    S(K_NULL, adem_specimen_section_info(SEC(f), NULL));
    END;
}
PROBE(p_slice_def_init)
{
    BEGIN;
    NOOP(adem_slice_def_init(NULL));
    END;
}
PROBE(p_specimen_slice_create)
{
    BEGIN;
    adem_specimen *o = NULL;
    adem_slice_def d, z;
    adem_slice_def_init(&d);
    memset(&z, 0, sizeof z);
#define SLC(set) (set, adem_specimen_slice_create(&o, SP(f), &d))
    S(K_NULL, adem_specimen_slice_create(NULL, SP(f), &d));
    S(K_NULL, adem_specimen_slice_create(&o, NULL, &d));
    S(K_NULL, adem_specimen_slice_create(&o, SP(f), NULL));
    S(K_UNINIT, adem_specimen_slice_create(&o, SP(f), &z));
    S(K_RANGE, SLC(d.normal_axis = 3));
    S(K_NEG, SLC(d.normal_axis = -1));
    S(K_INF, SLC(d.position = INFINITY));
    S(K_HUGE, SLC(d.position = 1e300));
    S(K_RANGE, SLC(d.position = 0.029));
    S(K_NEG, SLC(d.thickness = -1));
    S(K_ZERO, SLC(d.thickness = 0));
    S(K_NAN, SLC(d.thickness = NAN));
    S(K_HUGE, SLC(d.thickness = 1.0));
    S(K_NEG, SLC(d.min_chip_volume = -1));
    S(K_INF, SLC(d.min_chip_volume = INFINITY));
    S(K_ORDER, adem_specimen_slice_create(&o, SEC(f), &d));
    S(K_ORDER, adem_specimen_slice_create(&o, PSEC(f), &d));
#undef SLC
    END;
}
PROBE(p_specimen_slice_stats_get)
{
    BEGIN;
    adem_slice_stats st;
    S(K_NULL, adem_specimen_slice_stats_get(NULL, SP(f)));
    S(K_NULL, adem_specimen_slice_stats_get(&st, NULL));
    S(K_ORDER, adem_specimen_slice_stats_get(&st, SP(f)));
    END;
}
PROBE(p_plane_section_def_init)
{
    BEGIN;
    NOOP(adem_plane_section_def_init(NULL));
    END;
}
PROBE(p_specimen_plane_section_create)
{
    BEGIN;
    adem_specimen *o = NULL;
    adem_plane_section_def d, z;
    adem_plane_section_def_init(&d);
    memset(&z, 0, sizeof z);
#define PSC(set) (set, adem_specimen_plane_section_create(&o, SP(f), &d))
    S(K_NULL, adem_specimen_plane_section_create(NULL, SP(f), &d));
    S(K_NULL, adem_specimen_plane_section_create(&o, NULL, &d));
    S(K_NULL, adem_specimen_plane_section_create(&o, SP(f), NULL));
    S(K_UNINIT, adem_specimen_plane_section_create(&o, SP(f), &z));
    S(K_RANGE, PSC(d.normal_axis = 3));
    S(K_NEG, PSC(d.normal_axis = -1));
    S(K_INF, PSC(d.position = INFINITY));
    S(K_RANGE, PSC(d.position = 5.0));
    S(K_NEG, PSC(d.thickness = -1));
    S(K_NEG, PSC(d.mastic_radius = -1));
    S(K_HUGE, PSC(d.mastic_radius = 1.0));
    S(K_HUGE, PSC(d.mastic_radius = 1e-7));
    S(K_RANGE, PSC(d.air_voids_pct = 100));
    S(K_RANGE, PSC(d.bond_gap_ratio = 1));
    S(K_ZERO, PSC(d.pebble_max = 0));
    S(K_NEG, PSC(d.min_chip_area = -1));
    S(K_NEG, PSC(d.threads = -1));
    S(K_HUGE, PSC(d.threads = 2147483647));
    S(K_ORDER, adem_specimen_plane_section_create(&o, PSEC(f), &d));
#undef PSC
    END;
}
PROBE(p_specimen_plane_section_stats_get)
{
    BEGIN;
    adem_plane_section_stats s;
    S(K_NULL, adem_specimen_plane_section_stats_get(NULL, PSEC(f)));
    S(K_NULL, adem_specimen_plane_section_stats_get(&s, NULL));
    S(K_ORDER, adem_specimen_plane_section_stats_get(&s, SP(f)));
    END;
}
PROBE(p_specimen_get_section_polygon)
{
    BEGIN;
    double v[6];
    int32_t n;
    S(K_NULL, adem_specimen_get_section_polygon(NULL, 0, v, 2, &n));
    S(K_ORDER, adem_specimen_get_section_polygon(SP(f), 0, v, 2, &n));
    S(K_RANGE, adem_specimen_get_section_polygon(PSEC(f), -1, v, 2, &n));
    S(K_RANGE, adem_specimen_get_section_polygon(PSEC(f), INT64_MAX, v, 2, &n));
    S(K_ZERO, adem_specimen_get_section_polygon(PSEC(f), 0, v, 0, &n));
    END;
}
PROBE(p_specimen_save)
{
    BEGIN;
    S(K_NULL, adem_specimen_save(NULL, PATH(f, "s.h5")));
    S(K_NULL, adem_specimen_save(SP(f), NULL));
    S(K_ZERO, adem_specimen_save(SP(f), ""));
    S(K_RANGE, adem_specimen_save(SP(f), PATH(f, "no/dir/s.h5")));
    END;
}
PROBE(p_specimen_load)
{
    BEGIN;
    adem_specimen *o = NULL;
    S(K_NULL, adem_specimen_load(NULL, SPFILE(f)));
    S(K_NULL, adem_specimen_load(&o, NULL));
    S(K_RANGE, adem_specimen_load(&o, PATH(f, "missing.h5")));
    S(K_RANGE, adem_specimen_load(&o, JUNK(f)));
    S(K_ZERO, adem_specimen_load(&o, ""));
    S(K_ORDER, adem_specimen_load(&o, CKPT(f)));
    END;
}

/* ================================================================ wheel_tracking.h */

PROBE(p_wheel_def_init)
{
    BEGIN;
    NOOP(adem_wheel_def_init(NULL));
    END;
}
PROBE(p_fixture_wheel_create)
{
    BEGIN;
    adem_fixture *o = NULL;
    adem_wheel_def d, z;
    adem_wheel_def_init(&d);
    memset(&z, 0, sizeof z);
    d.material = 1;
#define WC(set) (set, adem_fixture_wheel_create(&o, W(f), &d))
    S(K_NULL, adem_fixture_wheel_create(NULL, W(f), &d));
    S(K_NULL, adem_fixture_wheel_create(&o, NULL, &d));
    S(K_NULL, adem_fixture_wheel_create(&o, W(f), NULL));
    S(K_UNINIT, adem_fixture_wheel_create(&o, W(f), &z));
    S(K_ZERO, WC(d.radius = 0));
    S(K_NAN, WC(d.width = NAN));
    S(K_INF, WC(d.centre[0] = INFINITY));
    S(K_ZERO, WC(d.axis[1] = 0));
    S(K_RANGE, WC((d.direction[0] = 0, d.direction[1] = 1)));
    S(K_NEG, WC(d.travel = -1));
    S(K_ZERO, WC(d.pass_time = 0));
    S(K_RANGE, WC(d.drive = (adem_wheel_drive)5));
    S(K_ZERO, WC(d.reversal_fraction = 0));
    S(K_RANGE, WC(d.reversal_fraction = 0.6));
    S(K_RANGE, WC(d.rolling = 2));
    S(K_ZERO, WC(d.load = 0));
    S(K_NAN, WC(d.load = NAN));
    S(K_NEG, WC(d.load_ramp_time = -1));
    S(K_ORDER, WC(d.start_delay = 0.01));
    S(K_ZERO, WC(d.contact_stiffness = 0));
    S(K_RANGE, WC(d.relax = 2));
    S(K_NEG, WC(d.integral_time = -1));
    S(K_NEG, WC(d.max_velocity = -1));
    S(K_RANGE, WC(d.material = 9));
    S(K_HUGE, WC(d.radius = 1e300));
#undef WC
    END;
}
PROBE(p_fixture_wheel_destroy)
{
    BEGIN;
    NOOP(adem_fixture_wheel_destroy(NULL));
    NOOP(adem_fixture_wheel_destroy(PLANE(f)));
    END;
}
PROBE(p_fixture_wheel_state_get)
{
    BEGIN;
    adem_wheel_state s;
    S(K_NULL, adem_fixture_wheel_state_get(NULL, WHEEL(f)));
    S(K_NULL, adem_fixture_wheel_state_get(&s, NULL));
    S(K_ORDER, adem_fixture_wheel_state_get(&s, PLANE(f)));
    END;
}
PROBE(p_fixture_wheel_state_set)
{
    BEGIN;
    adem_wheel_state s;
    memset(&s, 0, sizeof s);
    S(K_NULL, adem_fixture_wheel_state_set(NULL, &s));
    S(K_NULL, adem_fixture_wheel_state_set(WHEEL(f), NULL));
    S(K_ORDER, adem_fixture_wheel_state_set(USER(f), &s));
    S(K_NAN, (adem_fixture_wheel_state_get(&s, WHEEL(f)), s.position[2] = NAN,
              adem_fixture_wheel_state_set(WHEEL(f), &s)));
    S(K_INF, (adem_fixture_wheel_state_get(&s, WHEEL(f)), s.clock = INFINITY,
              adem_fixture_wheel_state_set(WHEEL(f), &s)));
    S(K_NEG, (adem_fixture_wheel_state_get(&s, WHEEL(f)), s.passes_done = -1,
              adem_fixture_wheel_state_set(WHEEL(f), &s)));
    S(K_NEG, (adem_fixture_wheel_state_get(&s, WHEEL(f)), s.crossings = -1,
              adem_fixture_wheel_state_set(WHEEL(f), &s)));
    S(K_NAN, (adem_fixture_wheel_state_get(&s, WHEEL(f)), s.servo_integral = NAN,
              adem_fixture_wheel_state_set(WHEEL(f), &s)));
    S(K_NEG, (adem_fixture_wheel_state_get(&s, WHEEL(f)), s.clock = -1,
              adem_fixture_wheel_state_set(WHEEL(f), &s)));
    S(K_NEG, (adem_fixture_wheel_state_get(&s, WHEEL(f)), s.contacts = -1,
              adem_fixture_wheel_state_set(WHEEL(f), &s)));
    END;
}
PROBE(p_fixture_wheel_load_set)
{
    BEGIN;
    S(K_NULL, adem_fixture_wheel_load_set(NULL, 10));
    S(K_ZERO, adem_fixture_wheel_load_set(WHEEL(f), 0));
    S(K_NEG, adem_fixture_wheel_load_set(WHEEL(f), -1));
    S(K_NAN, adem_fixture_wheel_load_set(WHEEL(f), NAN));
    S(K_INF, adem_fixture_wheel_load_set(WHEEL(f), INFINITY));
    S(K_ORDER, adem_fixture_wheel_load_set(PLANE(f), 10));
    END;
}
PROBE(p_fixture_wheel_pass_get)
{
    BEGIN;
    adem_wheel_pass p;
    S(K_NULL, adem_fixture_wheel_pass_get(NULL, WHEEL(f)));
    S(K_NULL, adem_fixture_wheel_pass_get(&p, NULL));
    S(K_ORDER, adem_fixture_wheel_pass_get(&p, WHEEL(f))); /* no pass yet */
    S(K_ORDER, adem_fixture_wheel_pass_get(&p, CYL(f)));
    END;
}
PROBE(p_fixture_wheel_cylinder_get)
{
    BEGIN;
    adem_fixture *o;
    S(K_NULL, adem_fixture_wheel_cylinder_get(NULL, WHEEL(f)));
    S(K_NULL, adem_fixture_wheel_cylinder_get(&o, NULL));
    S(K_ORDER, adem_fixture_wheel_cylinder_get(&o, CYL(f)));
    END;
}
PROBE(p_wheel_drive_eval)
{
    BEGIN;
    double u;
    int64_t p;
    adem_wheel_def d, z;
    adem_wheel_def_init(&d);
    memset(&z, 0, sizeof z);
    S(K_NULL, adem_wheel_drive_eval(NULL, &p, &d, 1));
    S(K_NULL, adem_wheel_drive_eval(&u, &p, NULL, 1));
    S(K_UNINIT, adem_wheel_drive_eval(&u, &p, &z, 1));
    S(K_NAN, adem_wheel_drive_eval(&u, &p, &d, NAN));
    S(K_INF, adem_wheel_drive_eval(&u, &p, &d, INFINITY));
    S(K_NEG, adem_wheel_drive_eval(&u, &p, &d, -1));
    S(K_ZERO, (d.pass_time = 0, adem_wheel_drive_eval(&u, &p, &d, 1)));
    S(K_RANGE, (d.drive = (adem_wheel_drive)3, adem_wheel_drive_eval(&u, &p, &d, 1)));
    S(K_HUGE, adem_wheel_drive_eval(&u, &p, &d, 1e300));
    END;
}
PROBE(p_wheel_tracking_def_init)
{
    BEGIN;
    NOOP(adem_wheel_tracking_def_init(NULL));
    END;
}
PROBE(p_wheel_tracking_create)
{
    BEGIN;
    adem_wheel_tracking *o = NULL;
    adem_wheel_tracking_def d, z;
    adem_wheel_tracking_def_init(&d);
    memset(&z, 0, sizeof z);
    d.wheel.travel = 0.02, d.lambda = 1000.0, d.passes = 1, d.threads = 1;
#define WTC(set) (d.source = WTSRC(f), set, adem_wheel_tracking_create(&o, &d))
    S(K_NULL, adem_wheel_tracking_create(NULL, &d));
    S(K_NULL, adem_wheel_tracking_create(&o, NULL));
    S(K_UNINIT, adem_wheel_tracking_create(&o, &z));
    S(K_RANGE, WTC(d.specimen = (adem_wheel_tracking_specimen)4));
    S(K_NEG, WTC(d.section_thickness = -1));
    S(K_NEG, WTC(d.min_chip_area = -1));
    S(K_ZERO, WTC(d.macro.E1 = 0));
    S(K_RANGE, WTC(d.nu = 0.6));
    S(K_NEG, WTC((d.micro.K_mn = -1, d.micro.C_mn = 1)));
    S(K_ORDER, WTC((adem_burgers_micro_from_macro(&d.micro, &d.macro, 2e-3, 0.35),
                    d.micro_lambda = 50)));
    S(K_NEG, WTC(d.aggregate_stiffness = -1));
    S(K_ZERO, WTC(d.aggregate_stiffness_ratio = 0));
    S(K_NAN, WTC(d.aggregate_friction = NAN));
    S(K_ZERO, WTC(d.wheel.radius = 0));
    S(K_HUGE, WTC(d.wheel.travel = 10));
    S(K_ZERO, WTC(d.patch_length = 0));
    S(K_NEG, WTC(d.wheel_friction = -1));
    S(K_INF, WTC(d.mould_friction = INFINITY));
    S(K_ZERO, WTC((d.passes = 0, d.minutes = 0)));
    S(K_NEG, WTC(d.passes = -5));
    S(K_ZERO, WTC(d.passes_per_minute = 0));
    S(K_RANGE, WTC(d.lambda = 0.5));
    S(K_RANGE, WTC(d.density_scale = 0.5));
    S(K_RANGE, WTC(d.raise_light_bodies = 2));
    S(K_NEG, WTC(d.dt = -1));
    S(K_ZERO, WTC(d.safety = 0));
    S(K_RANGE, WTC(d.local_damping = 1.5));
    S(K_NEG, WTC(d.threads = -1));
    S(K_HUGE, WTC(d.wheel.travel = 0.07)); /* longer than the 60 mm section */
#undef WTC
    END;
}
PROBE(p_wheel_tracking_destroy)
{
    BEGIN;
    NOOP(adem_wheel_tracking_destroy(NULL));
    END;
}
PROBE(p_wheel_tracking_info_get)
{
    BEGIN;
    adem_wheel_tracking_info o;
    S(K_NULL, adem_wheel_tracking_info_get(NULL, WT(f)));
    S(K_NULL, adem_wheel_tracking_info_get(&o, NULL));
    END;
}
PROBE(p_wheel_tracking_run)
{
    BEGIN;
    S(K_NULL, adem_wheel_tracking_run(NULL, 1, NULL, NULL));
    S(K_NEG, adem_wheel_tracking_run(WT(f), -1, NULL, NULL));
    S(K_HUGE, adem_wheel_tracking_run(WT(f), INT64_MIN, NULL, NULL));
    END;
}
PROBE(p_wheel_tracking_passes_get)
{
    BEGIN;
    adem_wheel_tracking_pass p[1];
    size_t n;
    S(K_NULL, adem_wheel_tracking_passes_get(p, 1, &n, NULL));
    S(K_NULL, adem_wheel_tracking_passes_get(p, 1, NULL, WT(f)));
    END;
}
PROBE(p_wheel_tracking_ds_compute)
{
    BEGIN;
    double o;
    S(K_NULL, adem_wheel_tracking_ds_compute(NULL, 1e-3, 2e-3, 42));
    S(K_NAN, adem_wheel_tracking_ds_compute(&o, NAN, 2e-3, 42));
    S(K_INF, adem_wheel_tracking_ds_compute(&o, 1e-3, INFINITY, 42));
    S(K_ORDER, adem_wheel_tracking_ds_compute(&o, 2e-3, 1e-3, 42));
    S(K_ZERO, adem_wheel_tracking_ds_compute(&o, 1e-3, 1e-3, 42));
    S(K_ZERO, adem_wheel_tracking_ds_compute(&o, 1e-3, 2e-3, 0));
    S(K_NEG, adem_wheel_tracking_ds_compute(&o, 1e-3, 2e-3, -42));
    S(K_NAN, adem_wheel_tracking_ds_compute(&o, 1e-3, 2e-3, NAN));
    S(K_HUGE, adem_wheel_tracking_ds_compute(&o, 0, 1e-320, 42));
    END;
}
PROBE(p_wheel_tracking_parts_get)
{
    BEGIN;
    adem_world *w;
    S(K_NULL, adem_wheel_tracking_parts_get(&w, NULL, NULL, NULL));
    END;
}
PROBE(p_wheel_tracking_specimen_get)
{
    BEGIN;
    const adem_specimen *s;
    S(K_NULL, adem_wheel_tracking_specimen_get(NULL, WT(f)));
    S(K_NULL, adem_wheel_tracking_specimen_get(&s, NULL));
    END;
}
PROBE(p_wheel_tracking_mould_get)
{
    BEGIN;
    adem_fixture *m[5];
    size_t n;
    S(K_NULL, adem_wheel_tracking_mould_get(m, 5, &n, NULL));
    S(K_NULL, adem_wheel_tracking_mould_get(NULL, 5, &n, WT(f)));
    END;
}
PROBE(p_wheel_tracking_checkpoint_write)
{
    BEGIN;
    S(K_NULL, adem_wheel_tracking_checkpoint_write(NULL, PATH(f, "w.h5")));
    S(K_NULL, adem_wheel_tracking_checkpoint_write(WT(f), NULL));
    S(K_ZERO, adem_wheel_tracking_checkpoint_write(WT(f), ""));
    S(K_RANGE, adem_wheel_tracking_checkpoint_write(WT(f), PATH(f, "no/dir/w.h5")));
    END;
}
PROBE(p_wheel_tracking_checkpoint_restore)
{
    BEGIN;
    S(K_NULL, adem_wheel_tracking_checkpoint_restore(NULL, PATH(f, "w.h5")));
    S(K_NULL, adem_wheel_tracking_checkpoint_restore(WT(f), NULL));
    S(K_RANGE, adem_wheel_tracking_checkpoint_restore(WT(f), PATH(f, "missing.h5")));
    S(K_RANGE, adem_wheel_tracking_checkpoint_restore(WT(f), JUNK(f)));
    S(K_ORDER, adem_wheel_tracking_checkpoint_restore(WT(f), CKPT(f)));
    S(K_ORDER, adem_wheel_tracking_checkpoint_restore(WT(f), SPFILE(f)));
    END;
}
PROBE(p_wheel_tracking_state_transfer)
{
    BEGIN;
    S(K_NULL, adem_wheel_tracking_state_transfer(NULL, WT(f)));
    S(K_NULL, adem_wheel_tracking_state_transfer(WT(f), NULL));
    S(K_ORDER, adem_wheel_tracking_state_transfer(WT(f), WT(f))); /* no pass run */
    END;
}
PROBE(p_wheel_tracking_aggregates_get)
{
    BEGIN;
    adem_wheel_tracking_aggregate a[1];
    size_t n;
    S(K_NULL, adem_wheel_tracking_aggregates_get(a, 1, &n, NULL));
    S(K_NULL, adem_wheel_tracking_aggregates_get(a, 1, NULL, WT(f)));
    S(K_ZERO, adem_wheel_tracking_aggregates_get(a, 0, &n, WT(f)));
    END;
}
PROBE(p_wheel_tracking_contacts_get)
{
    BEGIN;
    adem_wheel_tracking_contacts c[2 * ADEM_WT_CONTACT_TYPES];
    S(K_NULL, adem_wheel_tracking_contacts_get(c, 10, NULL, NULL, NULL));
    S(K_NULL, adem_wheel_tracking_contacts_get(NULL, 10, NULL, NULL, WT(f)));
    S(K_ZERO, adem_wheel_tracking_contacts_get(c, 9, NULL, NULL, WT(f)));
    S(K_ZERO, adem_wheel_tracking_contacts_get(c, 0, NULL, NULL, WT(f)));
    END;
}
PROBE(p_wheel_tracking_chains_get)
{
    BEGIN;
    adem_wheel_tracking_chain c[1];
    size_t n;
    double m;
    S(K_NULL, adem_wheel_tracking_chains_get(c, 1, &n, &m, NULL));
    S(K_NULL, adem_wheel_tracking_chains_get(c, 1, NULL, &m, WT(f)));
    END;
}

/* ================================================================ the table */

typedef struct probe_row {
    const char *name, *module;
    probe_fn probe;
} probe_row;

#define R(mod, fn) {"adem_" #fn, #mod, p_##fn}
static const probe_row rows[] = {
    R(base, status_str), R(base, status_name), R(base, last_error), R(base, clear_error),
    R(base, version), R(base, version_number),

    R(world, world_def_init), R(world, world_create), R(world, world_destroy),
    R(world, world_set_threads), R(world, world_set_gravity), R(world, material_def_init),
    R(world, world_add_material), R(world, world_material_count), R(world, world_add_ball),
    R(world, world_add_balls), R(world, clump_def_init), R(world, world_add_clump),
    R(world, world_add_clumps),
    R(world, world_body_mass_props), R(world, world_body_count), R(world, world_sphere_count),
    R(world, world_body_info), R(world, state_width), R(world, world_get_state),
    R(world, world_spheres_get), R(world, world_set_state), R(world, world_set_external_force),
    R(world, world_set_fixed), R(world, world_get_stats), R(world, world_get_timings),
    R(world, world_reset_timings), R(world, world_state_hash), R(world, world_get_contacts),
    R(world, world_state_copy), R(world, world_time_set),

    R(contact, linear_def_init), R(contact, contact_model_linear_create),
    R(contact, contact_model_destroy), R(contact, contact_model_law),
    R(contact, world_set_contact_model), R(contact, burgers_def_init),
    R(contact, contact_model_burgers_create), R(contact, world_bond_contacts),
    R(contact, world_bond_counts), R(contact, world_bonds_add), R(contact, world_contact_law_get),
    R(contact, world_contact_states_get), R(contact, world_contact_states_set),

    R(integrator, integrator_def_init), R(integrator, integrator_create),
    R(integrator, integrator_destroy), R(integrator, integrator_run_steps),
    R(integrator, integrator_run_until), R(integrator, integrator_dt),
    R(integrator, integrator_set_dt), R(integrator, integrator_critical_dt),
    R(integrator, integrator_mass_scaling_get),

    R(fixture, plane_def_init), R(fixture, fixture_plane_create), R(fixture, fixture_box_create),
    R(fixture, fixture_user_create), R(fixture, fixture_set_user_free),
    R(fixture, fixture_user_info), R(fixture, fixture_destroy), R(fixture, fixture_set_velocity),
    R(fixture, fixture_translate), R(fixture, fixture_position), R(fixture, fixture_wall_force),
    R(fixture, fixture_contact_count), R(fixture, cylinder_def_init),
    R(fixture, fixture_cylinder_create), R(fixture, fixture_angular_velocity_set),
    R(fixture, fixture_wall_torque_get), R(fixture, fixture_contacts_get),

    R(material, burgers_creep_analytic), R(material, stress_history_create),
    R(material, stress_history_ramp_hold), R(material, stress_history_creep_recovery),
    R(material, cyclic_load_def_init), R(material, stress_history_cyclic),
    R(material, stress_history_destroy), R(material, stress_history_count),
    R(material, stress_history_knots), R(material, stress_history_eval),
    R(material, burgers_solver_def_init), R(material, burgers_response),
    R(material, burgers_fit_def_init), R(material, burgers_fit), R(material, creep_csv_def_init),
    R(material, creep_data_read), R(material, creep_data_read_into), R(material, creep_data_free),
    R(material, creep_data_ramp_get), R(material, creep_data_history_create),
    R(material, burgers_micro_from_macro), R(material, burgers_micro_mastic_aggregate),

    R(experiment, servo_def_init), R(experiment, fixture_servo_create),
    R(experiment, fixture_servo_destroy), R(experiment, fixture_servo_stress),
    R(experiment, fixture_servo_force), R(experiment, fixture_servo_target),
    R(experiment, fixture_servo_set_target), R(experiment, fixture_servo_position),
    R(experiment, fixture_servo_displacement), R(experiment, fixture_servo_wall),
    R(experiment, creep_test_def_init), R(experiment, creep_result_free),
    R(experiment, creep_test_run), R(experiment, creep_calibration_free),
    R(experiment, creep_test_calibrate), R(experiment, creep_test_elastic_run),
    R(experiment, creep_test_micro_predict),

    R(io, io_checkpoint_write), R(io, io_checkpoint_restore), R(io, io_checkpoint_extra_get),
    R(io, snapshot_def_init), R(io, snapshot_create), R(io, snapshot_fixture_add),
    R(io, snapshot_write), R(io, snapshot_step_count), R(io, snapshot_close),

    R(specimen, specimen_def_init), R(specimen, specimen_generate), R(specimen, specimen_destroy),
    R(specimen, specimen_get_def), R(specimen, specimen_connectivity_get),
    R(specimen, specimen_aperture_compute), R(specimen, specimen_is_loose), R(specimen, specimen_bounds),
    R(specimen, specimen_stats_get), R(specimen, specimen_aggregate_count),
    R(specimen, specimen_pebble_count), R(specimen, specimen_mastic_count),
    R(specimen, specimen_bond_count), R(specimen, specimen_mastic_radius),
    R(specimen, specimen_get_aggregate), R(specimen, specimen_get_aggregate_shape),
    R(specimen, specimen_get_pebbles), R(specimen, specimen_get_pebble_offsets),
    R(specimen, specimen_get_mastic), R(specimen, specimen_get_bonds),
    R(specimen, specimen_add_to_world), R(specimen, specimen_get_world_ids),
    R(specimen, compact_def_init), R(specimen, specimen_compact), R(specimen, specimen_section),
    R(specimen, specimen_section_info), R(specimen, plane_section_def_init),
    R(specimen, specimen_plane_section_create), R(specimen, specimen_plane_section_stats_get),
    R(specimen, specimen_get_section_polygon), R(specimen, slice_def_init),
    R(specimen, specimen_slice_create), R(specimen, specimen_slice_stats_get),
    R(specimen, specimen_save),
    R(specimen, specimen_load),

    R(wheel_tracking, wheel_def_init), R(wheel_tracking, fixture_wheel_create),
    R(wheel_tracking, fixture_wheel_destroy), R(wheel_tracking, fixture_wheel_state_get),
    R(wheel_tracking, fixture_wheel_state_set), R(wheel_tracking, fixture_wheel_load_set),
    R(wheel_tracking, fixture_wheel_pass_get), R(wheel_tracking, fixture_wheel_cylinder_get),
    R(wheel_tracking, wheel_drive_eval), R(wheel_tracking, wheel_tracking_def_init),
    R(wheel_tracking, wheel_tracking_create), R(wheel_tracking, wheel_tracking_destroy),
    R(wheel_tracking, wheel_tracking_info_get), R(wheel_tracking, wheel_tracking_run),
    R(wheel_tracking, wheel_tracking_passes_get), R(wheel_tracking, wheel_tracking_ds_compute),
    R(wheel_tracking, wheel_tracking_parts_get), R(wheel_tracking, wheel_tracking_mould_get),
    R(wheel_tracking, wheel_tracking_specimen_get),
    R(wheel_tracking, wheel_tracking_checkpoint_write),
    R(wheel_tracking, wheel_tracking_checkpoint_restore),
    R(wheel_tracking, wheel_tracking_state_transfer),
    R(wheel_tracking, wheel_tracking_aggregates_get),
    R(wheel_tracking, wheel_tracking_contacts_get), R(wheel_tracking, wheel_tracking_chains_get),
};
#undef R
#define N_ROWS ((int)(sizeof rows / sizeof rows[0]))
