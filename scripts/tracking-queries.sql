-- Questions about bridges through time (docs/tracking.md). Set the tracking first, e.g.
--   sqlite3 -header -column data/arches.db -cmd ".parameter set :t 1" < scripts/tracking-queries.sql
-- (`SELECT * FROM trackings;` lists them).

-- the trackings in this database
SELECT tracking_id, analysis_id, run_id, min_size, threshold, frames, first_cycle, last_cycle, tracks, events
FROM trackings;

-- lifetime of bridges by size at birth (tracks whose birth and end were both seen)
SELECT first_size AS size, COUNT(*) AS tracks, AVG(ended_cycle - born_cycle) AS mean_lifetime,
       MAX(ended_cycle - born_cycle) AS longest
FROM bridge_tracks WHERE tracking_id = :t AND born_by <> 'start' AND ended_cycle IS NOT NULL
GROUP BY size ORDER BY size;

-- survival curve S(tau): of the tracks born in the window and observable for tau cycles, the
-- fraction still there tau cycles after birth
WITH RECURSIVE taus(tau) AS (SELECT 0 UNION ALL SELECT tau + 1 FROM taus WHERE tau < 30)
SELECT tau, COUNT(*) AS observable,
       AVG(COALESCE(t.ended_cycle, k.last_cycle + 1) > t.born_cycle + tau) AS S
FROM taus JOIN bridge_tracks t JOIN trackings k ON k.tracking_id = t.tracking_id
WHERE t.tracking_id = :t AND t.born_by <> 'start' AND t.born_cycle + tau <= k.last_cycle
GROUP BY tau;

-- theta of surviving bridges against their age (degrees)
SELECT age, COUNT(*) AS bridges, AVG(theta) * 180 / pi() AS mean_theta_deg
FROM tracked_bridges WHERE tracking_id = :t AND axis_defined AND NOT wraps AND born_by <> 'start'
GROUP BY age ORDER BY age;

-- events per step by kind
SELECT kind, COUNT(*) * 1.0 / (SELECT frames - 1 FROM trackings WHERE tracking_id = :t) AS per_step
FROM bridge_events WHERE tracking_id = :t GROUP BY kind ORDER BY per_step DESC;

-- the longest-lived tracks, with their sizes
SELECT track_id, born_by, ended_by, born_cycle, COALESCE(ended_cycle, last_cycle + 1) - born_cycle AS lifetime,
       first_size, max_size, last_size
FROM bridge_tracks t WHERE tracking_id = :t ORDER BY lifetime DESC LIMIT 10;
