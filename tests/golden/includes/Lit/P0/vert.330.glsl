#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec3 lightDirection;
    vec4 lightColor;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out vec3 v_TEXCOORD1;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _221 = spvWorkaroundRowMajor(globals.viewProjection) * (spvWorkaroundRowMajor(globals.world) * a_POSITION0);
    vec2 _179 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _221.w) + _221.xy;
    vec4 _260 = _221;
    _260.x = _179.x;
    _260.y = _179.y;
    gl_Position = _260;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = mat3(spvWorkaroundRowMajor(globals.world)[0].xyz, spvWorkaroundRowMajor(globals.world)[1].xyz, spvWorkaroundRowMajor(globals.world)[2].xyz) * a_NORMAL0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

