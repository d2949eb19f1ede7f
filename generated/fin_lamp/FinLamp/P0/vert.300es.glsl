#version 300 es

layout(std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec3 worldLightPos;
    vec3 cameraPos;
    float lightPower;
    float lightBrightness;
    vec4 lightColor;
    vec4 lampColor;
    float finCount;
    float finDepth;
    float hotspotStretch;
} globals;

layout(location = 0) in vec3 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out vec4 v_TEXCOORD1;
out vec3 v_TEXCOORD2;

highp mat4 spvWorkaroundRowMajor(highp mat4 wrap) { return wrap; }
mediump mat4 spvWorkaroundRowMajorMP(mediump mat4 wrap) { return wrap; }

void main()
{
    vec4 _168 = spvWorkaroundRowMajor(globals.world) * vec4(a_POSITION0, 1.0);
    vec4 _173 = _168 / vec4(_168.w);
    gl_Position = spvWorkaroundRowMajor(globals.viewProjection) * _173;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = _173;
    v_TEXCOORD2 = normalize(globals.cameraPos - _173.xyz);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

