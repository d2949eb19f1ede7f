#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec3 cameraPos;
    vec4 glassColor;
    float rimStrength;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec3 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
out vec3 v_TEXCOORD0;
out vec3 v_TEXCOORD1;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _187 = spvWorkaroundRowMajor(globals.world) * vec4(a_POSITION0, 1.0);
    vec4 _210 = spvWorkaroundRowMajor(globals.viewProjection) * _187;
    vec2 _166 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _210.w) + _210.xy;
    vec4 _247 = _210;
    _247.x = _166.x;
    _247.y = _166.y;
    gl_Position = _247;
    v_TEXCOORD0 = mat3(spvWorkaroundRowMajor(globals.world)[0].xyz, spvWorkaroundRowMajor(globals.world)[1].xyz, spvWorkaroundRowMajor(globals.world)[2].xyz) * a_NORMAL0;
    v_TEXCOORD1 = globals.cameraPos - _187.xyz;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

