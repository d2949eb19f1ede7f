#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 lightPositions[4];
    vec4 lightColors[4];
    float lantern_lightCount;
    float heightScale;
    vec4 lantern_pixel_offset;
} globals;

uniform sampler2D heightSampler;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec3 v_TEXCOORD0;
out vec3 v_TEXCOORD1;
out vec2 v_TEXCOORD2;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _257 = a_POSITION0 + vec4((a_NORMAL0 * textureLod(heightSampler, a_TEXCOORD0, 0.0).x) * globals.heightScale, 0.0);
    vec4 _261 = spvWorkaroundRowMajor(globals.worldViewProj) * _257;
    vec2 _215 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _261.w) + _261.xy;
    vec4 _303 = _261;
    _303.x = _215.x;
    _303.y = _215.y;
    gl_Position = _303;
    v_TEXCOORD0 = _257.xyz;
    v_TEXCOORD1 = a_NORMAL0;
    v_TEXCOORD2 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

