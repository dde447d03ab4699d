-- SPDX-License-Identifier: Apache-2.0
-- Compares PostGIS's answers (pg_result, from compare.sql) with semap's
-- (semap_expected, from semap_postgis_export) and prints the timing table.
-- Pairs must be the same sets; values (distances) equal to 1e-6. Queries
-- PostGIS ran only on a sample are timed, not compared.
\set ON_ERROR_STOP 1
\pset pager off
\pset footer off

CREATE TEMP TABLE mismatch AS
SELECT coalesce(e.query, p.query) AS query,
       coalesce(e.subject, p.subject) AS subject,
       coalesce(e.object, p.object) AS object,
       e.value AS semap_value, p.value AS postgis_value,
       CASE WHEN e.subject IS NULL THEN 'only PostGIS'
            WHEN p.subject IS NULL THEN 'only semap'
            ELSE 'value' END AS kind
FROM (SELECT * FROM semap_expected
      WHERE query IN (SELECT query FROM pg_timing WHERE complete)) e
FULL JOIN (SELECT * FROM pg_result
           WHERE query IN (SELECT query FROM pg_timing WHERE complete)) p
  ON e.query = p.query AND e.subject = p.subject AND e.object = p.object
WHERE e.subject IS NULL OR p.subject IS NULL
   OR (e.value IS NOT NULL OR p.value IS NOT NULL)
      AND (e.value IS NULL OR p.value IS NULL
           OR abs(e.value - p.value) > 1e-6);

\echo
\echo '== Mismatches (first 60)'
SELECT query, subject, object, kind, semap_value, postgis_value,
       postgis_value - semap_value AS diff
FROM mismatch ORDER BY query, subject, object LIMIT 60;

\echo
\echo '== semap vs PostGIS (best wall times; ratio = PostGIS / semap)'
SELECT t.query,
       t.pairs_tested AS pairs,
       s.results AS semap_rows,
       t.rows AS postgis_rows,
       round((s.wall_s * 1e6)::numeric, 1) AS semap_us,
       round((t.best_s * 1e3)::numeric, 2) AS postgis_ms,
       round((1e6 * t.best_s / nullif(t.pairs_tested, 0))::numeric, 3)
         AS postgis_us_per_pair,
       CASE WHEN t.complete
            THEN round((t.best_s / nullif(s.wall_s, 0))::numeric, 0)
            ELSE round((t.best_s * 89700.0 / t.pairs_tested
                        / nullif(s.wall_s, 0))::numeric, 0) END AS ratio,
       CASE WHEN t.complete
            THEN (SELECT count(*) FROM mismatch m WHERE m.query = t.query)::text
            ELSE 'n/a (sample)' END AS mismatches,
       t.note
FROM pg_timing t
LEFT JOIN semap_timing s
  ON s.query = regexp_replace(t.query, '_noprequery_sample$', '')
ORDER BY t.query;

\echo
SELECT round((best_s / pairs_tested * 89700)::numeric, 1)
         AS extrapolated_all_aabb3d_noprequery_s,
       round((1e3 * best_s / pairs_tested)::numeric, 2) AS ms_per_pair
FROM pg_timing WHERE NOT complete;

SELECT count(*) AS mismatch_count FROM mismatch \gset
\echo 'MISMATCHES:' :mismatch_count
