-- SPDX-License-Identifier: Apache-2.0
-- The PostGIS side of the comparison (run by bench/postgis/run.sh after the
-- exporter's SQL is loaded): derives the exact footprint and the solids,
-- builds GiST indexes, runs the same queries as semap (names of
-- bench/query_bench.cpp), times each one inside the server, and compares
-- the answers with semap_expected. psql variables: reps2d (repetitions of
-- the cheap queries), sample_every (the 3D containment without pre-query
-- is timed on every n-th pair only and extrapolated), body (1: run the
-- mesh distances).
\set ON_ERROR_STOP 1
\pset pager off
SET client_min_messages = warning;

-- ---- Derived geometry (not timed: semap's caches hold the same). ----
-- footprint2d: GEOS unions the body's projected triangles itself.
UPDATE inst SET footprint2d = ST_UnaryUnion(fp_tris)
  WHERE fp_tris IS NOT NULL AND NOT ST_IsEmpty(fp_tris);
-- GEOS's floating-point overlay can leave zero-area holes along shared
-- triangle edges (seen: desk_3, a hole 1e-15 m wide along a diagonal of its
-- top); the exact union has none. Rings below 1e-9 m^2 are dropped and
-- counted, so that the comparison is on the footprint both mean.
-- (ST_DumpRings gives each ring as a polygon.)
CREATE FUNCTION drop_sliver_holes(g geometry) RETURNS geometry
  LANGUAGE sql IMMUTABLE STRICT AS $$
  SELECT ST_Collect(array_agg(p ORDER BY path)) FROM (
    SELECT d.path, coalesce(ST_MakePolygon(ST_ExteriorRing(d.geom),
      (SELECT array_agg(ST_ExteriorRing(r.geom) ORDER BY r.path)
       FROM ST_DumpRings(d.geom) r
       WHERE r.path[1] > 0 AND ST_Area(r.geom) >= 1e-9)),
      ST_MakePolygon(ST_ExteriorRing(d.geom))) p
    FROM ST_Dump(g) d) q $$;
SELECT string_agg(name, ' ') AS footprints_with_sliver_holes
FROM inst WHERE footprint2d IS NOT NULL
  AND ST_NumGeometries(footprint2d) > 0
  AND EXISTS (SELECT 1 FROM ST_Dump(footprint2d) d, ST_DumpRings(d.geom) r
              WHERE r.path[1] > 0 AND ST_Area(r.geom) < 1e-9)
\gset
\echo 'GEOS footprints with zero-area holes (dropped):' :footprints_with_sliver_holes
UPDATE inst SET footprint2d = CASE WHEN ST_NumGeometries(footprint2d) = 1
    THEN ST_GeometryN(drop_sliver_holes(footprint2d), 1)
    ELSE drop_sliver_holes(footprint2d) END
  WHERE footprint2d IS NOT NULL AND NOT ST_IsEmpty(footprint2d);
-- Solids: the solid flag makes ST_3DIntersects, ST_3DDistance and SFCGAL
-- treat a closed surface as the volume it bounds.
ALTER TABLE inst ADD COLUMN aabb3d_solid geometry,
                 ADD COLUMN obb3d_solid geometry,
                 ADD COLUMN hull3d_solid geometry;
UPDATE inst SET aabb3d_solid = ST_MakeSolid(aabb3d),
                obb3d_solid = ST_MakeSolid(obb3d),
                hull3d_solid = ST_MakeSolid(hull3d);
CREATE INDEX ON inst USING gist (pos2d);
CREATE INDEX ON inst USING gist (aabb2d);
CREATE INDEX ON inst USING gist (obb2d);
CREATE INDEX ON inst USING gist (hull2d);
CREATE INDEX ON inst USING gist (footprint2d);
CREATE INDEX ON inst USING gist (aabb3d_solid gist_geometry_ops_nd);
ANALYZE inst;

-- Strict 3D containment of solid a in solid b (ST_Within's meaning: a in
-- b and the interiors meet). PostGIS 3.3 has no 3D within/contains, so it
-- is computed with SFCGAL: a minus b is empty, and a has a volume (then
-- its interior meets b's). For a point: it lies in the closed solid and not
-- on its boundary surface.
CREATE FUNCTION within3d(a geometry, b geometry) RETURNS boolean
  LANGUAGE sql IMMUTABLE STRICT AS $$
  SELECT ST_3DIntersects(a, b) AND ST_IsEmpty(ST_3DDifference(a, b))
         AND ST_Volume(a) > 0 $$;
CREATE FUNCTION point_within3d(p geometry, solid geometry, surface geometry)
  RETURNS boolean LANGUAGE sql IMMUTABLE STRICT AS $$
  SELECT NOT ST_IsEmpty(ST_3DIntersection(p, solid))
         AND ST_IsEmpty(ST_3DIntersection(p, surface)) $$;

-- ---- Timing harness: best wall time of `reps` runs inside the server,
-- planning included; the rows of the last run are kept in pg_result. ----
CREATE TABLE pg_result (query text, subject text, object text, value float8);
CREATE TABLE pg_timing (query text PRIMARY KEY, best_s float8, reps int,
                        pairs_tested bigint, rows bigint, complete boolean,
                        note text);
CREATE FUNCTION bench(q text, body text, reps int, complete boolean,
                      pairs bigint, note text DEFAULT '')
  RETURNS void LANGUAGE plpgsql AS $$
DECLARE
  t0 timestamptz;
  dt float8;
  best float8 := 'Infinity';
  n bigint;
BEGIN
  FOR i IN 1..reps LOOP
    DELETE FROM pg_result WHERE query = q;
    t0 := clock_timestamp();
    EXECUTE format('INSERT INTO pg_result SELECT %L, x.* FROM (%s) AS x',
                   q, body);
    GET DIAGNOSTICS n = ROW_COUNT;
    dt := extract(epoch FROM clock_timestamp() - t0);
    best := least(best, dt);
  END LOOP;
  INSERT INTO pg_timing VALUES (q, best, reps, pairs, n, complete, note);
  RAISE NOTICE '% : % rows, best % s', q, n, round(best::numeric, 4);
END $$;

SET client_min_messages = notice;
-- bench() returns nothing worth printing; NOTICEs (stderr) say what ran.
\o /dev/null
\echo '== 2D containment (Table 4), ST_Within with GiST indexes'
SELECT bench('t4_room_aabb2d_all_pos2d', $q$
  SELECT s.name s, o.name o, NULL::float8 v FROM inst o JOIN inst s
  ON ST_Within(s.pos2d, o.aabb2d) WHERE o.is_room AND s.name <> o.name $q$,
  :reps2d, true, 5382);
SELECT bench('t4_room_hull2d_all_pos2d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_Within(s.pos2d, o.hull2d) WHERE o.is_room AND s.name <> o.name $q$,
  :reps2d, true, 5382);
SELECT bench('t4_room_aabb2d_all_aabb2d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_Within(s.aabb2d, o.aabb2d) WHERE o.is_room AND s.name <> o.name $q$,
  :reps2d, true, 5382);
SELECT bench('t4_room_hull2d_all_hull2d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_Within(s.hull2d, o.hull2d) WHERE o.is_room AND s.name <> o.name $q$,
  :reps2d, true, 5382);
SELECT bench('t4_room_obb2d_all_obb2d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_Within(s.obb2d, o.obb2d) WHERE o.is_room AND s.name <> o.name $q$,
  :reps2d, true, 5382);
SELECT bench('t4_room_fp2d_all_fp2d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_Within(s.footprint2d, o.footprint2d)
  WHERE o.is_room AND s.name <> o.name $q$, :reps2d, true, 5382);
SELECT bench('t4_all_aabb2d_all_pos2d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_Within(s.pos2d, o.aabb2d) WHERE s.name <> o.name $q$,
  :reps2d, true, 89700);
SELECT bench('t4_all_hull2d_all_pos2d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_Within(s.pos2d, o.hull2d) WHERE s.name <> o.name $q$,
  :reps2d, true, 89700);
SELECT bench('t4_all_aabb2d_all_aabb2d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_Within(s.aabb2d, o.aabb2d) WHERE s.name <> o.name $q$,
  :reps2d, true, 89700);
SELECT bench('t4_all_hull2d_all_hull2d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_Within(s.hull2d, o.hull2d) WHERE s.name <> o.name $q$,
  :reps2d, true, 89700);
SELECT bench('t4_all_obb2d_all_obb2d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_Within(s.obb2d, o.obb2d) WHERE s.name <> o.name $q$,
  :reps2d, true, 89700);
SELECT bench('t4_all_fp2d_all_fp2d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_Within(s.footprint2d, o.footprint2d) WHERE s.name <> o.name $q$,
  :reps2d, true, 89700);

\echo '== Within range'
SELECT bench('chair_near_table_2d', $q$
  SELECT s.name, o.name, ST_Distance(s.pos2d, o.hull2d) FROM inst s JOIN inst o
  ON ST_DWithin(s.pos2d, o.hull2d, 1.0)
  WHERE 'Chair' = ANY(s.classes) AND 'Table' = ANY(o.classes)
    AND s.name <> o.name $q$, :reps2d, true, 925);
SELECT bench('mug_near_chair_hull3d', $q$
  SELECT s.name, o.name, ST_3DDistance(s.hull3d_solid, o.hull3d_solid)
  FROM inst s JOIN inst o
  ON ST_3DDWithin(s.hull3d_solid, o.hull3d_solid, 1.0)
  WHERE 'Mug' = ANY(s.classes) AND 'OfficeChair' = ANY(o.classes)
    AND s.name <> o.name $q$, 1, true, 532);

\echo '== Minimum distance, chairs x mugs (ST_3DDistance)'
SELECT bench('chair_mug_dist_aabb3d', $q$
  SELECT s.name, o.name, ST_3DDistance(s.aabb3d_solid, o.aabb3d_solid)
  FROM inst s, inst o WHERE 'Chair' = ANY(s.classes)
    AND 'Mug' = ANY(o.classes) $q$, :reps2d, true, 1036);
SELECT bench('chair_mug_dist_obb3d', $q$
  SELECT s.name, o.name, ST_3DDistance(s.obb3d_solid, o.obb3d_solid)
  FROM inst s, inst o WHERE 'Chair' = ANY(s.classes)
    AND 'Mug' = ANY(o.classes) $q$, 1, true, 1036);
SELECT bench('chair_mug_dist_hull3d', $q$
  SELECT s.name, o.name, ST_3DDistance(s.hull3d_solid, o.hull3d_solid)
  FROM inst s, inst o WHERE 'Chair' = ANY(s.classes)
    AND 'Mug' = ANY(o.classes) $q$, 1, true, 1036);
SELECT CASE WHEN :body = 1 THEN bench('chair_mug_dist_body', $q$
  SELECT s.name, o.name, ST_3DDistance(s.body, o.body)
  FROM inst s, inst o WHERE 'Chair' = ANY(s.classes)
    AND 'Mug' = ANY(o.classes) $q$, 1, true, 1036) END;

\echo '== Strict 3D containment on aabb3d (SFCGAL), Table 5: 2D pre-query'
SELECT bench('t4_room_aabb3d_all_aabb3d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_CoveredBy(s.aabb2d, o.aabb2d)
  WHERE o.is_room AND s.name <> o.name
    AND within3d(s.aabb3d_solid, o.aabb3d_solid) $q$, 1, true, 5382,
  '2D pre-query ST_CoveredBy(aabb2d), then SFCGAL');
SELECT bench('t4_room_aabb3d_all_pos3d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_CoveredBy(s.pos2d, o.aabb2d)
  WHERE o.is_room AND s.name <> o.name
    AND point_within3d(s.pos, o.aabb3d_solid, o.aabb3d) $q$, 1, true, 5382,
  '2D pre-query ST_CoveredBy(pos2d, aabb2d), then SFCGAL');
SELECT bench('t4_all_aabb3d_all_aabb3d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_CoveredBy(s.aabb2d, o.aabb2d)
  WHERE s.name <> o.name
    AND within3d(s.aabb3d_solid, o.aabb3d_solid) $q$, 1, true, 89700,
  '2D pre-query ST_CoveredBy(aabb2d), then SFCGAL');
SELECT bench('t4_all_aabb3d_all_pos3d', $q$
  SELECT s.name, o.name, NULL::float8 FROM inst o JOIN inst s
  ON ST_CoveredBy(s.pos2d, o.aabb2d)
  WHERE s.name <> o.name
    AND point_within3d(s.pos, o.aabb3d_solid, o.aabb3d) $q$, 1, true, 89700,
  '2D pre-query ST_CoveredBy(pos2d, aabb2d), then SFCGAL');
SELECT count(*) AS prequery_survivors_all_aabb3d FROM inst o JOIN inst s
  ON ST_CoveredBy(s.aabb2d, o.aabb2d) WHERE s.name <> o.name \gset
\echo 3D tests after the 2D pre-query (All x All aabb3d): :prequery_survivors_all_aabb3d

\echo '== Strict 3D containment without pre-query: every' :sample_every 'th pair, extrapolated to 89700'
SELECT bench('t4_all_aabb3d_all_aabb3d_noprequery_sample', format($f$
  SELECT s, o, NULL::float8 FROM (
    SELECT s.name s, o.name o, s.aabb3d_solid a, o.aabb3d_solid b,
           row_number() OVER (ORDER BY s.name, o.name) k
    FROM inst s, inst o WHERE s.name <> o.name) p
  WHERE k %% %s = 0 AND within3d(a, b) $f$, :sample_every), 1, false,
  89700 / :sample_every, 'sample only; total = per pair x 89700');
\o
SET client_min_messages = warning;
