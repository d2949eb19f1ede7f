#version 450

layout(location = 0) in vec4 a_POSITION0;

void main()
{
    gl_Position = a_POSITION0;
}

