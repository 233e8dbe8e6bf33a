// The lecture's shaders (../shared/reference/gl/lecture.vert and
// lecture.frag, GLSL 4.00) ported to GLSL ES 3.00 for WebGL2, generalised
// as `luxel render --integrator raster --glsl-exact` generalises them:
// each object's material (ka·Ia, kd, ks, α) instead of the constants, and
// the scene's point and directional lights (colour × intensity) summed,
// each as the lecture's one light. With one white point light and the
// lecture's material this is lecture.frag line for line.
//
// Besides the lecture's per-fragment (Phong) shading, the same model is
// evaluated once per face (flat) or per vertex (Gouraud), with the
// mirror's cos α = E·R or Blinn-Phong's cos α = n·H. Each choice, and the
// number of lights, is compiled into a program of its own (`sources`), so
// no fragment branches on them — on a software GPU that is the frame rate.

export const MAX_LIGHTS = 8;
export const MAX_MATERIALS = 32;

// The light model, shared by both stages: a material's constants (ka·Ia, α), kd, ks.
const model = `
uniform vec4 Lights[${2 * MAX_LIGHTS}]; // (kind: 0 point, 1 directional; camera-space position, or direction toward the light), (colour × intensity, 0)

// lecture.frag's colour for normal n, eye direction EyeDirection (camera space).
vec3 lecture(vec3 Normal, vec3 EyeDirection, vec4 ambientAlpha, vec3 diffuse, vec3 specular) {
    vec3 ambient = ambientAlpha.rgb;
    float alpha = ambientAlpha.a;
    vec3 n = normalize( Normal );
    vec3 E = normalize( EyeDirection );
    vec3 color = ambient;
    for (int i = 0; i < LIGHTS; i++) {
        vec4 light = Lights[2 * i];
        vec3 LightDirection = light.x == 0.0 ? light.yzw + EyeDirection : light.yzw;
        vec3 l = normalize( LightDirection );
        float cosTheta = clamp( dot( n,l ), 0.0, 1.0 );
        vec3 R = reflect(-l,n);
#if BLINN_PHONG
        float cosAlpha = clamp( dot( n, normalize(l + E) ), 0.0, 1.0 );
#else
        float cosAlpha = clamp( dot( E,R ), 0.0, 1.0 );
#endif
        vec3 I = Lights[2 * i + 1].rgb;
        color += diffuse * I * cosTheta + specular * I * pow(cosAlpha, alpha);
    }
    return color;
}
`;

const vertex = `
layout(location = 0) in vec3 vertexPosition_modelspace;
layout(location = 1) in vec3 vertexNormal_modelspace;
layout(location = 2) in float vertexMaterial;
uniform mat4 MVP;
uniform mat4 V;
uniform mat4 M;
out vec3 Normal;
out vec3 EyeDirection;
out vec3 GouraudColor;
// The object's material, looked up once a vertex (not once a fragment).
flat out vec4 AmbientAlpha;
flat out vec3 Diffuse;
flat out vec3 Specular;
uniform vec4 Materials[${3 * MAX_MATERIALS}]; // (ka·Ia, α), (kd, 0), (ks, 0)
${model}
void main(){
    gl_Position = MVP * vec4(vertexPosition_modelspace, 1.0);
    vec3 vertexPosition_cameraspace = (V * M * vec4(vertexPosition_modelspace, 1.0)).xyz;
    EyeDirection = vec3(0.0, 0.0, 0.0) - vertexPosition_cameraspace;
    Normal = (V * M * vec4(vertexNormal_modelspace, 0.0)).xyz;
    int m = int(vertexMaterial);
    AmbientAlpha = Materials[3 * m];
    Diffuse = Materials[3 * m + 1].rgb;
    Specular = Materials[3 * m + 2].rgb;
#if SHADING == 1
    GouraudColor = lecture(Normal, EyeDirection, AmbientAlpha, Diffuse, Specular);
#endif
}
`;

const fragment = `
precision highp float;
precision highp int;
in vec3 Normal;
in vec3 EyeDirection;
in vec3 GouraudColor;
flat in vec4 AmbientAlpha;
flat in vec3 Diffuse;
flat in vec3 Specular;
out vec4 color;
${model}
void main(){
#if SHADING == 1
    color = vec4(GouraudColor, 1.0);
#elif SHADING == 0
    // The face's normal, from the camera-space position's derivatives.
    vec3 p = -EyeDirection;
    color = vec4(lecture(cross(dFdx(p), dFdy(p)), EyeDirection, AmbientAlpha, Diffuse, Specular), 1.0);
#else
    color = vec4(lecture(Normal, EyeDirection, AmbientAlpha, Diffuse, Specular), 1.0);
#endif
}
`;

/// The two stages for `shading` (0 flat, 1 Gouraud, 2 Phong: the
/// lecture's), the mirror's or Blinn-Phong's highlight, and `lights` lights.
export function sources({ shading, blinnPhong, lights }) {
  const head = `#version 300 es
#define SHADING ${shading}
#define BLINN_PHONG ${blinnPhong ? 1 : 0}
#define LIGHTS ${lights}
`;
  return { vertex: head + vertex, fragment: head + fragment };
}
