#version 300 es

layout(std140) uniform Globals
{
    layout(row_major) mat4 WorldViewProj;
    vec3 lantern_Gains;
    vec2 Center;
    float Channel;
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

highp mat4 spvWorkaroundRowMajor(highp mat4 wrap) { return wrap; }
mediump mat4 spvWorkaroundRowMajorMP(mediump mat4 wrap) { return wrap; }

void main()
{
    Gains = globals.lantern_Gains;
    gl_Position = spvWorkaroundRowMajor(globals.WorldViewProj) * mix(a_POSITION0, a_POSITION1, vec4(globals.Center.x));
    v_NORMAL0 = a_NORMAL0;
    v_TANGENT0 = a_TANGENT0;
    v_BINORMAL0 = cross(a_NORMAL0, a_TANGENT0.xyz);
    v_COLOR1 = vec4(Gains, determinant(mat3(spvWorkaroundRowMajor(globals.WorldViewProj)[0].xyz, spvWorkaroundRowMajor(globals.WorldViewProj)[1].xyz, spvWorkaroundRowMajor(globals.WorldViewProj)[2].xyz)));
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

