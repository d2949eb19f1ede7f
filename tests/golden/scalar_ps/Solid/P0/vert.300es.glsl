#version 300 es

layout(location = 0) in vec4 a_POSITION0;

void main()
{
    gl_Position = a_POSITION0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

