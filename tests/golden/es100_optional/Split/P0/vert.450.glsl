#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 World;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 0) out vec3 v_TEXCOORD0;

void main()
{
    gl_Position = globals.World * a_POSITION0;
    v_TEXCOORD0 = (mat3x4(globals.World[0], globals.World[1], globals.World[2]) * a_NORMAL0).xyz;
}

