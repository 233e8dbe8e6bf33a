/* Embree's side of `luxel bench rays`: the same mesh and the same rays,
 * traced by Embree 3 (Debian's libembree-dev) on one thread, so the ray
 * engine's targets are measured against Embree in the same sitting.
 *
 *   embree_rays MESH.ply RAYS.bin
 *
 * MESH.ply is what `luxel bench mesh` writes (binary little-endian, x y z
 * and optionally nx ny nz floats a vertex, uchar-counted uint faces of
 * three); RAYS.bin is what `luxel bench rays MESH --save-rays RAYS.bin`
 * writes. Prints the build time and closest-hit / any-hit Mrays/s for
 * single rays (rtcIntersect1 / rtcOccluded1) and packets of 8 and 16
 * (rtcIntersect8/16), each for the primary and the incoherent set, best
 * of three rounds. Not part of the test suite (see README.md here). */

#include <embree3/rtcore.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void fail(const char *what) {
    fprintf(stderr, "embree_rays: %s\n", what);
    exit(2);
}

static char *slurp(const char *path, size_t *size) {
    FILE *f = fopen(path, "rb");
    if (!f) fail("cannot open an input file");
    fseek(f, 0, SEEK_END);
    *size = (size_t)ftell(f);
    fseek(f, 0, SEEK_SET);
    char *data = malloc(*size + 1);
    if (!data || fread(data, 1, *size, f) != *size) fail("cannot read an input file");
    fclose(f);
    data[*size] = 0;
    return data;
}

typedef struct { float o[3], d[3]; } Ray;

static float far_value(void) { return 1e30f; }

static double trace(RTCScene scene, const Ray *rays, size_t n, int width, int any, size_t *hits) {
    struct RTCIntersectContext ctx;
    double best = 1e30;
    for (int round = 0; round < 3; round++) {
        size_t h = 0;
        double t0 = now();
        if (width == 1) {
            for (size_t i = 0; i < n; i++) {
                const Ray *r = &rays[i];
                rtcInitIntersectContext(&ctx);
                if (any) {
                    struct RTCRay ray = {r->o[0], r->o[1], r->o[2], 0.0f, r->d[0], r->d[1], r->d[2], 0.0f, far_value(), -1, 0, 0};
                    rtcOccluded1(scene, &ctx, &ray);
                    h += ray.tfar < 0.0f;
                } else {
                    struct RTCRayHit rh;
                    memset(&rh, 0, sizeof rh);
                    rh.ray.org_x = r->o[0]; rh.ray.org_y = r->o[1]; rh.ray.org_z = r->o[2];
                    rh.ray.dir_x = r->d[0]; rh.ray.dir_y = r->d[1]; rh.ray.dir_z = r->d[2];
                    rh.ray.tfar = far_value(); rh.ray.mask = -1;
                    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                    rtcIntersect1(scene, &ctx, &rh);
                    h += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                }
            }
        } else {
            int valid[16];
            for (size_t i = 0; i < n; i += (size_t)width) {
                rtcInitIntersectContext(&ctx);
                if (width == 8) {
                    struct RTCRayHit8 p;
                    memset(&p, 0, sizeof p);
                    for (int l = 0; l < 8; l++) {
                        size_t k = i + l;
                        valid[l] = k < n ? -1 : 0;
                        const Ray *r = &rays[k < n ? k : n - 1];
                        p.ray.org_x[l] = r->o[0]; p.ray.org_y[l] = r->o[1]; p.ray.org_z[l] = r->o[2];
                        p.ray.dir_x[l] = r->d[0]; p.ray.dir_y[l] = r->d[1]; p.ray.dir_z[l] = r->d[2];
                        p.ray.tfar[l] = far_value(); p.ray.mask[l] = -1;
                        p.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
                    }
                    if (any) {
                        rtcOccluded8(valid, scene, &ctx, &p.ray);
                        for (int l = 0; l < 8; l++) h += valid[l] && p.ray.tfar[l] < 0.0f;
                    } else {
                        rtcIntersect8(valid, scene, &ctx, &p);
                        for (int l = 0; l < 8; l++) h += valid[l] && p.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
                    }
                } else {
                    struct RTCRayHit16 p;
                    memset(&p, 0, sizeof p);
                    for (int l = 0; l < 16; l++) {
                        size_t k = i + l;
                        valid[l] = k < n ? -1 : 0;
                        const Ray *r = &rays[k < n ? k : n - 1];
                        p.ray.org_x[l] = r->o[0]; p.ray.org_y[l] = r->o[1]; p.ray.org_z[l] = r->o[2];
                        p.ray.dir_x[l] = r->d[0]; p.ray.dir_y[l] = r->d[1]; p.ray.dir_z[l] = r->d[2];
                        p.ray.tfar[l] = far_value(); p.ray.mask[l] = -1;
                        p.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
                    }
                    if (any) {
                        rtcOccluded16(valid, scene, &ctx, &p.ray);
                        for (int l = 0; l < 16; l++) h += valid[l] && p.ray.tfar[l] < 0.0f;
                    } else {
                        rtcIntersect16(valid, scene, &ctx, &p);
                        for (int l = 0; l < 16; l++) h += valid[l] && p.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
                    }
                }
            }
        }
        double t = now() - t0;
        if (t < best) best = t;
        *hits = h;
    }
    return (double)n / best / 1e6;
}

int main(int argc, char **argv) {
    if (argc != 3) fail("usage: embree_rays MESH.ply RAYS.bin");
    size_t ply_size, rays_size;
    char *ply = slurp(argv[1], &ply_size);
    char *end = strstr(ply, "end_header\n");
    if (!end) fail("not a PLY file");
    long nv = 0, nf = 0;
    int props = 0;
    for (char *line = ply; line < end; line = strchr(line, '\n') + 1) {
        if (sscanf(line, "element vertex %ld", &nv) == 1) continue;
        if (sscanf(line, "element face %ld", &nf) == 1) continue;
        if (!strncmp(line, "property float", 14) && nf == 0) props++;
    }
    if (!strstr(ply, "binary_little_endian") || nv <= 0 || nf <= 0 || props < 3) fail("expected the binary little-endian PLY `luxel bench mesh` writes");
    const char *body = end + strlen("end_header\n");
    if ((size_t)(body - ply) + (size_t)nv * props * 4 + (size_t)nf * 13 > ply_size) fail("the PLY file is shorter than its header says");

    RTCDevice device = rtcNewDevice("threads=1");
    if (!device) fail("rtcNewDevice failed");
    double t0 = now();
    RTCScene scene = rtcNewScene(device);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    float *v = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), (size_t)nv);
    unsigned *f = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), (size_t)nf);
    for (long i = 0; i < nv; i++) memcpy(&v[3 * i], body + (size_t)i * props * 4, 12);
    const char *faces = body + (size_t)nv * props * 4;
    for (long i = 0; i < nf; i++) {
        if ((unsigned char)faces[13 * i] != 3) fail("a face is not a triangle");
        memcpy(&f[3 * i], faces + 13 * i + 1, 12);
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    double t1 = now();
    rtcCommitScene(scene);
    double build = now() - t1;
    (void)t0;

    char *raw = slurp(argv[2], &rays_size);
    if (rays_size < 24 || memcmp(raw, "LUXRAYS1", 8)) fail("not a LUXRAYS1 file (luxel bench rays --save-rays)");
    uint64_t counts[2];
    memcpy(counts, raw + 8, 16);
    if (24 + (counts[0] + counts[1]) * sizeof(Ray) != rays_size) fail("the rays file's size does not match its counts");
    const Ray *rays = (const Ray *)(raw + 24);

    printf("Embree %d.%d.%d, one thread: %ld triangles, BVH build %.3f s\n", RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH, nf, build);
    const char *names[2] = {"primary", "incoherent"};
    const Ray *sets[2] = {rays, rays + counts[0]};
    for (int s = 0; s < 2; s++) {
        for (int w = 1; w <= 16; w *= (w == 1 ? 8 : 2)) {
            size_t hc, ha;
            double c = trace(scene, sets[s], counts[s], w, 0, &hc);
            double a = trace(scene, sets[s], counts[s], w, 1, &ha);
            printf("%10s, %2d ray%s a query: closest-hit %6.2f Mrays/s, any-hit %6.2f Mrays/s; %.1f%% hit\n", names[s], w, w == 1 ? " " : "s", c, a, 100.0 * (double)hc / (double)counts[s]);
        }
    }
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
    free(raw);
    free(ply);
    return 0;
}
