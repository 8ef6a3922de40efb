-- Example questions for the arches store (docs/pipeline.md describes every table).
--   sqlite3 -header -column data/arches.db < scripts/query-examples.sql
-- Every query is plain SQL on the tables and views of schema version 6.

-- Schema version and when it was applied.
SELECT version, description, applied_at FROM schema_migrations;

-- Each run's parameters (the full list is a JSON object; json_extract reads one).
SELECT run_id, generation_kind, seed, amplitude, n_mobile, n_base, box_lx, box_ly,
       json_extract(parameters, '$.mc_sweeps') AS mc_sweeps,
       json_extract(parameters, '$.drop_path_budget') AS delta
FROM runs;

-- Analyses: the original one of each run and every replay, never overwritten.
SELECT analysis_id, kind, analyzer_version, expected_items, completed_at, description FROM analyses;

-- Per configuration: phi, <Z> both ways, p(alpha), unstabilised count, bridge count.
SELECT run_id, sequence, cycle, analysis_id, phi_bulk, z_mean_eq1, z_mean_contacts,
       p_alpha0, p_alpha1, p_alpha2, p_alpha3, n_unstabilised, n_bridges
FROM configuration_stats ORDER BY run_id, sequence, analysis_id LIMIT 20;

-- Run means per analysis.
SELECT * FROM run_summary;

-- Crystallinity (docs/crystallinity.md): the crystallised configurations (more than 5 % of the
-- mobile spheres crystalline), their largest crystal and how it lies in the box; NULL for
-- analyses stored before schema version 5 (replay them).
SELECT run_id, sequence, cycle, analysis_id, crystalline_fraction, largest_crystal, q6_global,
       crystal_flat, crystal_axis
FROM configuration_stats WHERE crystalline_fraction > 0.05 ORDER BY run_id, sequence, analysis_id;

-- Run means without the crystallised configurations.
SELECT run_id, analysis_id, COUNT(*) AS configurations, AVG(phi_bulk), AVG(z_mean_eq1)
FROM configuration_stats WHERE crystalline_fraction <= 0.05 GROUP BY run_id, analysis_id;

-- Packings of several sizes (schema version 6): each configuration's range of diameters, and
-- how the spheres of each size are held (alpha) and how many sit in bridges of two or more.
SELECT run_id, sequence, analysis_id, diameter_min, diameter_max
FROM configuration_stats WHERE diameter_max > diameter_min ORDER BY run_id, sequence, analysis_id;
SELECT s.analysis_id, s.diameter, COUNT(*) AS spheres, AVG(s.alpha) AS mean_alpha,
       AVG(CASE WHEN b.size >= 2 THEN 1.0 ELSE 0.0 END) AS in_bridges
FROM spheres s JOIN bridges b ON b.analysis_id = s.analysis_id AND b.config_id = s.config_id AND b.label = s.bridge
WHERE s.fixed = 0 GROUP BY s.analysis_id, s.diameter ORDER BY s.analysis_id, s.diameter;

-- Bridge size distribution p(n) = n N(n) / N_tot over a whole run (first analysis).
SELECT b.size, COUNT(*) AS n_bridges,
       1.0 * b.size * COUNT(*) / (SELECT SUM(n_stabilised) FROM configuration_results WHERE analysis_id = 1) AS p_n
FROM bridges b WHERE b.analysis_id = 1 GROUP BY b.size ORDER BY b.size;

-- Fraction of spheres in bridges of two or more, and string-like fraction of those bridges.
SELECT analysis_id,
       1.0 * SUM(CASE WHEN size >= 2 THEN size ELSE 0 END) / SUM(size) AS in_bridges_n_ge_2,
       AVG(CASE WHEN size >= 2 THEN string_like END) AS string_like_fraction
FROM bridges GROUP BY analysis_id;

-- Orientation: mean theta (degrees) by size, n >= 2 with a defined axis.
SELECT size, COUNT(*) AS n, AVG(theta) * 180 / 3.141592653589793 AS mean_theta_deg,
       AVG(inertia) AS mean_M, AVG(sharpness) AS mean_sharpness
FROM bridges WHERE analysis_id = 1 AND size >= 2 AND axis_defined = 1 GROUP BY size ORDER BY size LIMIT 20;

-- Both forms of the moment of inertia by size: M = (1/n) sum |r x u|^2 as the paper prints it
-- (inertia) and the sum sum |r x u|^2 (inertia_sum, = n M), with the sharpness of each; bridges
-- that close around the periodic box (wraps) left out. Rows stored before schema version 3 got
-- their sum forms from the migration (n M and sharpness / sqrt(n)).
SELECT size, COUNT(*) AS n, AVG(inertia) AS mean_M, AVG(inertia_sum) AS mean_M_sum,
       AVG(sharpness) AS mean_sharpness, AVG(sharpness_sum) AS mean_sharpness_sum
FROM bridges WHERE analysis_id = 1 AND size >= 2 AND axis_defined = 1 AND wraps = 0
GROUP BY size ORDER BY size LIMIT 20;

-- Vertical profile: bridges (n >= 2) per 2-sigma slab of the centre-of-mass height.
SELECT CAST(com_z / 2 AS INTEGER) * 2 AS z_slab, COUNT(*) AS bridges, AVG(theta) AS mean_theta
FROM bridges WHERE analysis_id = 1 AND size >= 2 GROUP BY z_slab ORDER BY z_slab;

-- Per sphere: position, fixed flag, three supports, alpha, bridge, tetrahedron volume.
SELECT sphere_id, x, y, z, fixed, support0, support1, support2, alpha, bridge, tetra_volume
FROM spheres WHERE analysis_id = 1 AND config_id = (SELECT MIN(config_id) FROM configurations)
ORDER BY sphere_id LIMIT 10;

-- Tetrahedron-volume histogram (bins of 0.01 sigma^3).
SELECT ROUND(tetra_volume, 2) AS volume, COUNT(*) FROM spheres
WHERE analysis_id = 1 AND tetra_volume IS NOT NULL GROUP BY volume ORDER BY volume;

-- The members of the largest bridge of one configuration, through json_each.
SELECT b.label, b.size, m.value AS member
FROM bridges b, json_each(b.members) m
WHERE b.analysis_id = 1 AND b.config_id = (SELECT MIN(config_id) FROM configurations) AND b.label = 0;

-- Two analyses of the same configurations side by side (a replay should agree exactly).
SELECT c.run_id, c.sequence, r1.z_mean_eq1 AS z_first, r2.z_mean_eq1 AS z_replay, r2.analysis_id
FROM configurations c
JOIN configuration_results r1 ON r1.config_id = c.config_id AND r1.analysis_id = 1
JOIN configuration_results r2 ON r2.config_id = c.config_id AND r2.analysis_id > 1
LIMIT 10;
