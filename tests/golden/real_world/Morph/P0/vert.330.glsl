#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 WorldViewProj;
    vec3 lantern_Gains;
    vec2 Center;
    float Channel;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec4 a_POSITION1;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 6) in vec4 a_TANGENT0;
out vec3 v_NORMAL0;
out vec4 v_TANGENT0;
out vec3 v_BINORMAL0;
out vec4 v_COLOR1;
vec3 Gains;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    Gains = globals.lantern_Gains;
    vec4 _250 = spvWorkaroundRowMajor(globals.WorldViewProj) * mix(a_POSITION0, a_POSITION1, vec4(globals.Center.x));
    vec2 _222 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _250.w) + _250.xy;
    vec4 _338 = _250;
    _338.x = _222.x;
    _338.y = _222.y;
    gl_Position = _338;
    v_NORMAL0 = a_NORMAL0;
    v_TANGENT0 = a_TANGENT0;
    v_BINORMAL0 = cross(a_NORMAL0, a_TANGENT0.xyz);
    v_COLOR1 = vec4(Gains, determinant(mat3(spvWorkaroundRowMajor(globals.WorldViewProj)[0].xyz, spvWorkaroundRowMajor(globals.WorldViewProj)[1].xyz, spvWorkaroundRowMajor(globals.WorldViewProj)[2].xyz)));
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

