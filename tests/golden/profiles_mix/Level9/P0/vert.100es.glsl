#version 100

uniform vec4 Globals[4];
attribute vec4 a_POSITION0;

void main()
{
    gl_Position = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

