#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec3 lightDirection;
    vec4 lightColor;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 0) out vec2 v_TEXCOORD0;
layout(location = 1) out vec3 v_TEXCOORD1;

void main()
{
    gl_Position = globals.viewProjection * (globals.world * a_POSITION0);
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = mat3(globals.world[0].xyz, globals.world[1].xyz, globals.world[2].xyz) * a_NORMAL0;
}

