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
// mirror's cos α = E·R or Blinn-Phong's cos α = n·H.

export const MAX_LIGHTS = 8;
export const MAX_MATERIALS = 32;

// The light and material model shared by both stages.
const model = `
uniform int LightCount;
uniform vec4 Lights[${2 * MAX_LIGHTS}];      // (kind: 0 point, 1 directional; camera-space position, or direction toward the light), (colour × intensity, 0)
uniform vec4 Materials[${3 * MAX_MATERIALS}]; // (ka·Ia, α), (kd, 0), (ks, 0)
uniform int BlinnPhong;

// lecture.frag's colour for normal n, eye direction EyeDirection (camera space), material m.
vec3 lecture(vec3 Normal, vec3 EyeDirection, int m) {
    vec3 ambient = Materials[3 * m].rgb;
    float alpha = Materials[3 * m].a;
    vec3 diffuse = Materials[3 * m + 1].rgb;
    vec3 specular = Materials[3 * m + 2].rgb;
    vec3 n = normalize( Normal );
    vec3 E = normalize( EyeDirection );
    vec3 color = ambient;
    for (int i = 0; i < LightCount; i++) {
        vec4 light = Lights[2 * i];
        vec3 LightDirection = light.x == 0.0 ? light.yzw + EyeDirection : light.yzw;
        vec3 l = normalize( LightDirection );
        float cosTheta = clamp( dot( n,l ), 0.0, 1.0 );
        vec3 R = reflect(-l,n);
        float cosAlpha = BlinnPhong == 1 ? clamp( dot( n, normalize(l + E) ), 0.0, 1.0 ) : clamp( dot( E,R ), 0.0, 1.0 );
        vec3 I = Lights[2 * i + 1].rgb;
        color += diffuse * I * cosTheta + specular * I * pow(cosAlpha, alpha);
    }
    return color;
}
`;

export const vertex = `#version 300 es
layout(location = 0) in vec3 vertexPosition_modelspace;
layout(location = 1) in vec3 vertexNormal_modelspace;
layout(location = 2) in float vertexMaterial;
uniform mat4 MVP;
uniform mat4 V;
uniform mat4 M;
uniform int Shading; // 0 flat, 1 Gouraud, 2 Phong (the lecture's)
out vec3 Normal;
out vec3 EyeDirection;
out vec3 GouraudColor;
flat out int Material;
${model}
void main(){
    gl_Position = MVP * vec4(vertexPosition_modelspace, 1.0);
    vec3 vertexPosition_cameraspace = (V * M * vec4(vertexPosition_modelspace, 1.0)).xyz;
    EyeDirection = vec3(0.0, 0.0, 0.0) - vertexPosition_cameraspace;
    Normal = (V * M * vec4(vertexNormal_modelspace, 0.0)).xyz;
    Material = int(vertexMaterial);
    GouraudColor = Shading == 1 ? lecture(Normal, EyeDirection, Material) : vec3(0.0);
}
`;

export const fragment = `#version 300 es
precision highp float;
precision highp int;
in vec3 Normal;
in vec3 EyeDirection;
in vec3 GouraudColor;
flat in int Material;
uniform int Shading;
out vec4 color;
${model}
void main(){
    if (Shading == 1) {
        color = vec4(GouraudColor, 1.0);
    } else if (Shading == 0) {
        // The face's normal, from the camera-space position's derivatives.
        vec3 p = -EyeDirection;
        color = vec4(lecture(cross(dFdx(p), dFdy(p)), EyeDirection, Material), 1.0);
    } else {
        color = vec4(lecture(Normal, EyeDirection, Material), 1.0);
    }
}
`;
